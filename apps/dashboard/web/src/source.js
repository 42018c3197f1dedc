// Where frames come from: the live loop's event stream, or a recorded run.
import { fillForward, collectNotes } from './model.js';

// The live stream: onFrame(frame) for each message, onConnection(ok) on changes.
export function openStream(token, onFrame, onConnection) {
  const events = new EventSource(`api/stream?token=${encodeURIComponent(token)}`);
  events.onopen = () => onConnection(true);
  events.onerror = () => onConnection(false);
  events.onmessage = (msg) => onFrame(JSON.parse(msg.data));
  return events;
}

// Recorded run i of a replay, whole: {info, frames, notes, end, path}.
export async function loadRecording(i) {
  const r = await fetch(`api/recording/${i}`);
  if (!r.ok) throw new Error(`recording ${i}: ${r.status}`);
  const run = await r.json();
  const frames = fillForward(run.frames);
  return { info: run.info, frames, notes: collectNotes(frames, run.end), end: run.end, path: run.path };
}

// Sends one command with the page's token; the reply's message when refused.
export async function sendCommand(token, body) {
  const r = await fetch('api/command', {
    method: 'POST',
    headers: { 'Content-Type': 'application/json', 'X-Rtlplan-Token': token },
    body: JSON.stringify(body),
  });
  const reply = await r.json();
  return r.ok ? null : `command refused (${r.status}): ${reply.message}`;
}

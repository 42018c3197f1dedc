// The rtlplan dashboard. Live (`rtlplan serve SCENARIO`): the loop's frames arrive by
// server-sent events, the episode so far (from t = 0) from /api/history when the page
// connects; commands go out as JSON POSTs with the token the server put in the page.
// Replay (`rtlplan serve --replay A [--compare B]`): recorded runs following one time
// slider; two of them overlaid on shared axes (each in its fixed colour) or side by
// side. Text from the spec, the scene or a recording goes into the page as text
// (textContent), never as markup; no inline script (the Content-Security-Policy allows
// only this origin's files).
import { createRunView } from './runview.js';
import { createPlots } from './plots.js';
import { createLiveControls, createReplayControls } from './controls.js';
import { openStream, loadRecording, sendCommand } from './source.js';
import { History, LiveNotes, frameIndexAt, behaviourColours, behaviourKeys } from './model.js';

const $ = (id) => document.getElementById(id);
const token = document.querySelector('meta[name="rtlplan-token"]').content;
const restricted = () => $('restricted').checked;
const labels = () => $('labels').checked;
// For tests: the runs' panels, the behaviours seen live, the time to first frame.
const hooks = { runs: [], behaviours: [] };
window.rtlplan = hooks;

const info = await (await fetch('api/info')).json();
if (info.mode === 'replay') await replay(info);
else await live(info);
for (const box of ['restricted', 'labels']) $(box).addEventListener('change', () => hooks.runs.forEach((r) => r.redraw()));
let resizing = 0;
window.addEventListener('resize', () => {
  cancelAnimationFrame(resizing);
  resizing = requestAnimationFrame(() => { hooks.runs.forEach((r) => r.resize()); hooks.overlay?.resize(); });
});

async function live(info) {
  document.body.classList.add('live');
  $('title').textContent = `${info.scenario || info.world} — live`;
  const note = (text) => { const li = document.createElement('li'); li.textContent = text; hooks.runs[0]?.log.prepend(li); };
  const command = async (body) => { const why = await sendCommand(token, body); if (why) note(why); };
  const onPick = (name, p) => {
    command({ type: 'event', event: { stain: [p.x, p.y], on: name, radius: 0.03 } });
    note(`stain placed on ${name} at (${p.x.toFixed(2)}, ${p.y.toFixed(2)})`);
  };
  const [colours] = behaviourColours([info.behaviours]);
  const run = await createRunView($('runs'), info, { span: 30, onPick, restricted, labels, colours });
  hooks.runs.push(run);
  const controls = createLiveControls(run.controls, info, command);
  // The episode from its start: the stream's frames from now on, the server's history
  // of what came before (asked once per episode), both within the same bound.
  const history = new History(8192);
  hooks.history = history;
  let historyOf = null;
  async function askHistory(episode) {
    historyOf = episode;
    const r = await fetch('api/history');
    if (r.ok && history.prepend(await r.json())) run.setFrames(history.frames, notes);
  }
  // The notes (switches with their reasons, events, reaches) come apart from the
  // frames, which a slow connection may skip: each frame says how far they go.
  const notes = new LiveNotes();
  let asking = false;
  async function askNotes() {
    asking = true;
    try {
      const r = await fetch(`api/notes?since=${notes.seq}`);
      if (r.ok) notes.merge(await r.json());
    } finally {
      asking = false;
    }
  }
  let last = null, drawn = 0;
  const connection = $('connection');
  openStream(token, (message) => {
    const frame = history.push(message);
    if (message.episode !== historyOf) askHistory(message.episode);
    if (message.episode !== notes.episode && notes.episode !== null) notes.clear();
    if (!asking && (message.notes_seq > notes.seq || message.episode !== notes.episode)) askNotes();
    if (!last || last.behaviour !== frame.behaviour) {
      hooks.behaviours.push(frame.behaviour);
      if (hooks.behaviours.length > 1000) hooks.behaviours.splice(0, 500);
    }
    last = frame;
    controls.show(frame);
    // The plots at most 10 times a second: the frames arrive at 30 Hz.
    const now = performance.now();
    run.setFrames(history.frames, notes, { plot: now - drawn > 100 });
    if (now - drawn > 100) drawn = now;
    run.show(frame);
    hooks.frames = (hooks.frames ?? 0) + 1;
    if (hooks.frames === 1) performance.mark('rtlplan-ready');
  }, (ok) => { connection.textContent = ok ? 'connected' : 'disconnected'; connection.className = ok ? 'good' : 'bad'; });
}

async function replay(info) {
  document.body.classList.add('replay');
  const compare = info.runs.length > 1;
  if (compare) document.body.classList.add('compare', 'overlay');
  $('connection').textContent = 'replay';
  $('connection').className = 'good';
  const runs = await Promise.all(info.runs.map((_, i) => loadRecording(i)));
  $('title').textContent = `replay of ${runs.map((r) => r.path).join(' and ')}`;
  const duration = Math.max(...runs.map((r) => r.frames[r.frames.length - 1].t));
  // One colour for what a behaviour does, in both runs.
  const colours = behaviourColours(runs.map((r) => r.info.behaviours));
  const views = [];
  for (const [i, r] of runs.entries()) {
    const view = await createRunView($('runs'), r.info, { index: i, restricted, labels, colours: colours[i], compare });
    view.setFrames(r.frames, r.notes);
    view.setVerdicts(r.end);
    if (compare) $('sides').append(view.side);
    views.push(view);
    hooks.runs.push(view);
  }
  let overlay = null;
  if (compare) {
    // Both runs on the same axes: one lane each on the timeline, each run's lines in
    // its own colour on every chart.
    overlay = createPlots($('overlay-charts'), {
      lanes: runs.map((r, i) => behaviourKeys(r.info.behaviours, colours[i])), runLabels: runs.map((r) => r.path), syncKey: 'overlay',
      onPickTime: (t, lane) => views[lane].explainAt(t),
    });
    overlay.setRuns(runs.map((r) => ({ frames: r.frames, notes: r.notes })));
    hooks.overlay = overlay;
    const mode = $('overlay-mode');
    mode.checked = true;
    mode.addEventListener('change', () => {
      document.body.classList.toggle('overlay', mode.checked);
      requestAnimationFrame(() => { views.forEach((v) => v.resize()); overlay.resize(); });
    });
  }
  const show = (t) => {
    views.forEach((v, i) => {
      const frames = runs[i].frames;
      v.show(frames[frameIndexAt(frames, t)], { now: t });
    });
    overlay?.setNow(t);
  };
  hooks.replay = createReplayControls($('replay-bar'), duration, show);
  hooks.replay.set(0);
  performance.mark('rtlplan-ready');
}

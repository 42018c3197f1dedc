// One run's panels: its status line, the 3-D view, the automaton, the plots and
// timeline, the planner's reasons, and the log of switches and events. Live and
// replay differ only in where the frames come from (source.js).
import { createView } from './view3d.js';
import { createAutomaton } from './automaton.js';
import { createPlots } from './plots.js';
import { reachOfSwitch, reachOutcome, switchNear } from './model.js';

const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2', '#17becf'];

function node(tag, className, content) {
  const e = document.createElement(tag);
  if (className) e.className = className;
  if (content !== undefined) e.textContent = content;
  return e;
}
const fixed = (v, d = 2) => (v == null ? '—' : Number(v).toFixed(d));

export async function createRunView(container, info, { index = 0, follow = 0, onPick = null, restricted = () => false, labels = () => false } = {}) {
  const root = node('section', 'run');
  root.dataset.run = String(index);
  const title = node('h2', 'run-title');
  title.append(node('span', 'name', `${info.scenario || info.world} — ${info.plant}`));
  const verdicts = node('span', 'verdicts');
  title.append(verdicts);
  const status = node('div', 'run-status');
  const time = node('b', 'time', '0.00'), behaviour = node('b', 'behaviour', '—'), plan = node('span', 'plan-status');
  status.append('t = ', time, ' s · behaviour ', behaviour, ' · ', plan);
  const grid = node('div', 'run-grid');
  const viewBox = node('div', 'view');
  const canvas = node('canvas', 'scene');
  viewBox.append(canvas);
  const autBox = node('div', 'automaton-panel');
  const svg = document.createElementNS('http://www.w3.org/2000/svg', 'svg');
  svg.setAttribute('class', 'automaton');
  svg.id = `automaton-${index}`;
  const tools = node('div', 'automaton-tools');
  const fitButton = node('button', '', 'whole automaton');
  const followButton = node('button', '', 'follow the state');
  tools.append(fitButton, followButton);
  autBox.append(svg, tools);
  grid.append(viewBox, autBox);
  const plotsBox = node('div', 'plots');
  const lower = node('div', 'run-lower');
  const explain = node('div', 'explain', 'Click the timeline or a line of the log for the planner\'s reason for a switch.');
  const log = node('ol', 'log');
  lower.append(explain, log);
  root.append(title, status, grid, plotsBox, lower);
  container.append(root);

  const colourOf = (b) => (b === 'hold' ? '#999' : PALETTE[Math.max(0, info.behaviours.findIndex((x) => x.name === b)) % PALETTE.length]);
  const pickable = new Set(info.scene?.bodies?.filter((b) => b.wipeable).map((b) => b.name) ?? []);
  const view = createView(canvas, { onPick, pickable });
  const automaton = await createAutomaton(svg, info.automaton, info.behaviours.map((b) => b.name));
  fitButton.onclick = () => automaton.fit();
  followButton.onclick = () => { automaton.follow(); if (current) automaton.update(current, restricted(), labels()); };
  let notes = { switches: [], events: [], reaches: [] };
  let logVersion = -1;
  let current = null;
  let explained = null;
  const plots = createPlots(plotsBox, { colourOf, follow, syncKey: `run${index}`, onPickTime: (t) => explainAt(t) });

  function explainSwitch(sw) {
    explained = sw;
    explain.replaceChildren();
    if (!sw) { explain.append('No switch there.'); return; }
    const add = (label, value) => { const p = node('div', 'line'); p.append(node('b', '', `${label}: `), value); explain.append(p); };
    explain.append(node('h3', '', `t = ${fixed(sw.t)} s: ${sw.from ?? '—'} → ${sw.to}`));
    add('reason', sw.reason);
    add('observations true', sw.sigma.length ? sw.sigma.join(', ') : 'none');
    add('state set', `{${sw.set.join(', ')}}, committed ${sw.state} → ${sw.next_state}`);
    const loop = sw.plan.slice(sw.plan_loop_start);
    add('plan', `${sw.plan.slice(0, sw.plan_loop_start + 1).join(' → ')}${loop.length > 1 ? `, then around ${loop.join(' → ')}` : ''}`);
    add('matched cube', sw.cube || '—');
    const reach = reachOfSwitch(notes.reaches, sw);
    if (reach) {
      const o = reachOutcome(reach, current ? current.t : Infinity);
      const detail = o.verdict === 'met' ? `met at ${fixed(reach.reached_at)} s, margin ${fixed(o.margin)} s`
        : o.verdict === 'missed' ? `missed (deadline ${fixed(o.due)} s)` : o.verdict;
      add('STL reach', `${reach.target}, ε ${fixed(reach.epsilon, 3)} m, t* ${fixed(reach.deadline)} s (due ${fixed(o.due)} s): ${detail}; closest ${fixed(reach.min_distance, 3)} m`);
    }
  }
  function explainAt(t) { explainSwitch(switchNear(notes.switches, t, 1.0)); }

  function renderLog() {
    const items = [
      ...notes.switches.map((s) => ({ t: s.t, text: `${s.from ?? '—'} → ${s.to}`, sw: s })),
      ...notes.events.map((e) => ({ t: e.t, text: `event: ${e.text}` })),
    ].sort((a, b) => b.t - a.t);
    log.replaceChildren(...items.slice(0, 400).map((it) => {
      const li = node('li', it.sw ? 'switch' : 'event', `t=${fixed(it.t)} s: ${it.text}`);
      if (it.sw) li.onclick = () => explainSwitch(it.sw);
      return li;
    }));
  }

  return {
    root,
    // The frames drawn by the plots (whole), with the notes they carry.
    setFrames(frames, newNotes) {
      const grew = newNotes !== notes || newNotes.version !== logVersion;
      logVersion = newNotes.version;
      notes = newNotes;
      plots.setData(frames, notes);
      if (grew) renderLog();
      if (explained) explainSwitch(explained);
    },
    // The run at one frame: every panel.
    show(frame, { now = null } = {}) {
      current = frame;
      time.textContent = fixed(frame.t);
      behaviour.textContent = frame.behaviour;
      plan.textContent = `${frame.status}, state ${frame.state} of a set of ${frame.state_set}`;
      view.update(frame);
      automaton.update(frame, restricted(), labels());
      if (now != null) plots.setNow(now);
    },
    setVerdicts(end) {
      verdicts.replaceChildren();
      if (!end) { verdicts.append(node('span', 'verdict', 'no end line: cut short')); return; }
      for (const v of end.verdicts) {
        const b = node('span', `verdict ${v.holds ? 'good' : 'bad'}`, `${v.holds ? '✓' : '✗'} ${v.name}`);
        b.title = v.detail;
        verdicts.append(b);
      }
    },
    explainSwitch,
    redraw() { if (current) automaton.update(current, restricted(), labels()); },
    resize() { plots.resize(); },
    view, automaton, plots,
    log, explain,
    frame: () => current,
  };
}

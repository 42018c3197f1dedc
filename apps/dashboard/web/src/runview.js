// One run's panels: its status line; the 3-D view and the automaton side by side (the
// bar between them and the one under them drag to resize; each can take the whole
// page); the timeline and the plots; and at the side the key to the propositions
// (every behaviour with what it does, every observation with its description and its
// value), the planner's reasons and the log of switches and events. Live and replay
// differ only in where the frames come from (source.js).
import { createView, TRAIL_SECONDS } from './view3d.js';
import { createAutomaton } from './automaton.js';
import { createPlots } from './plots.js';
import { reachOfSwitch, reachOutcome, switchNear, behaviourDoes, behaviourLabel, behaviourKeys, trailOf, RUN_COLOURS, RUN_NAMES } from './model.js';


function node(tag, className, content) {
  const e = document.createElement(tag);
  if (className) e.className = className;
  if (content !== undefined) e.textContent = content;
  return e;
}
const fixed = (v, d = 2) => (v == null ? '—' : Number(v).toFixed(d));

// A bar that resizes what lies beside it: onMove(dx, dy) from where the drag began.
function gutter(className, title, onStart, onMove, onEnd = () => {}) {
  const g = node('div', `gutter ${className}`);
  g.title = title;
  g.addEventListener('pointerdown', (e) => {
    e.preventDefault();
    g.setPointerCapture(e.pointerId);
    const x0 = e.clientX, y0 = e.clientY;
    onStart();
    const move = (m) => onMove(m.clientX - x0, m.clientY - y0);
    const up = () => { g.removeEventListener('pointermove', move); g.removeEventListener('pointerup', up); onEnd(); };
    g.addEventListener('pointermove', move);
    g.addEventListener('pointerup', up);
  });
  return g;
}
// A panel that can take the whole page (Escape brings it back).
function enlargeable(panel, button, onChange) {
  const set = (on) => {
    panel.classList.toggle('maximised', on);
    document.body.classList.toggle('has-maximised', on);
    button.textContent = on ? '✕ back' : '⤢ whole page';
    onChange(on);  // (its new size is read at once: the layout is redone when asked)
  };
  button.onclick = () => set(!panel.classList.contains('maximised'));
  window.addEventListener('keydown', (e) => { if (e.key === 'Escape' && panel.classList.contains('maximised')) set(false); });
  return set;
}

// colours: behaviour name → colour (shared by the runs shown); compare: a run of a
// comparison (titled A or B in its fixed colour).
export async function createRunView(container, info, { index = 0, span = null, onPick = null, restricted = () => false, labels = () => false, colours, compare = false } = {}) {
  const byName = new Map(info.behaviours.map((b) => [b.name, b]));
  const colourOf = (b) => colours.get(b) ?? '#a0a0a0';
  const root = node('section', 'run');
  root.dataset.run = String(index);

  // The status line.
  const head = node('div', 'run-head');
  const title = node('h2', 'run-title');
  if (compare) {
    const chip = node('span', 'run-chip', RUN_NAMES[index]);
    chip.style.background = RUN_COLOURS[index];
    title.append(chip);
  }
  title.append(node('span', 'name', `${info.scenario || info.world} — ${info.plant}`));
  const verdicts = node('span', 'verdicts');
  title.append(verdicts);
  const status = node('div', 'run-status');
  const time = node('b', 'time', '0.00'), behaviour = node('b', 'behaviour', '—'), does = node('span', 'does', ''), plan = node('span', 'plan-status');
  status.append('t = ', time, ' s · behaviour ', behaviour, ' ', does, ' · ', plan);
  head.append(title, status);

  // The 3-D view and the automaton, side by side.
  const top = node('div', 'run-top');
  const viewBox = node('div', 'view panel');
  const canvas = node('canvas', 'scene');
  const viewKey = node('div', 'view-key');
  const viewTools = node('div', 'panel-tools');
  const viewBig = node('button', 'enlarge', '⤢ whole page');
  const keyButton = node('button', 'key-toggle active', 'key');
  keyButton.title = 'show or hide what the view draws';
  keyButton.onclick = () => { viewKey.hidden = !viewKey.hidden; keyButton.classList.toggle('active', !viewKey.hidden); };
  viewTools.append(keyButton, viewBig);
  viewBox.append(canvas, viewKey, viewTools);
  const autBox = node('div', 'automaton-panel panel');
  const svg = document.createElementNS('http://www.w3.org/2000/svg', 'svg');
  svg.setAttribute('class', 'automaton');
  svg.id = `automaton-${index}`;
  const tools = node('div', 'automaton-tools panel-tools');
  const zoomOut = node('button', 'zoom-out', '−'), zoomIn = node('button', 'zoom-in', '+');
  zoomOut.title = 'zoom out'; zoomIn.title = 'zoom in (or the wheel; drag to pan)';
  const fitButton = node('button', 'fit', 'whole automaton');
  const followButton = node('button', 'follow', 'follow the state');
  const autBig = node('button', 'enlarge', '⤢ whole page');
  tools.append(zoomOut, zoomIn, fitButton, followButton, autBig);
  const autKey = node('div', 'automaton-key');
  autBox.append(svg, tools, autKey);
  const split = gutter('gutter-cols', 'drag to share the width between the 3-D view and the automaton',
    () => { split.start = viewBox.getBoundingClientRect().width; split.total = top.getBoundingClientRect().width; },
    (dx) => { top.style.setProperty('--split', `${Math.min(80, Math.max(20, 100 * (split.start + dx) / split.total))}%`); resizePanels(); });
  top.append(viewBox, split, autBox);
  const topGutter = gutter('gutter-rows top-gutter', 'drag to make the 3-D view and the automaton taller or shorter',
    () => { topGutter.start = top.getBoundingClientRect().height; },
    (dx, dy) => { top.style.height = `${Math.min(1200, Math.max(220, topGutter.start + dy))}px`; resizePanels(); });

  // The timeline and the plots.
  const charts = node('div', 'charts');

  // The side: the key, the planner's reasons, the log.
  const side = node('div', 'run-side');
  const controls = node('div', 'side-controls');
  const key = node('div', 'key-box');
  const keyBehaviours = node('ul', 'key-behaviours');
  const keyObservations = node('ul', 'key-observations');
  const behaviourRows = new Map(), observationRows = new Map();
  const fillKey = (list, obs, rows, orows) => {
    for (const b of [...info.behaviours, { name: 'hold', kind: 'hold' }]) {
      const li = node('li');
      const sw = node('span', 'swatch');
      sw.style.background = colourOf(b.name);
      li.append(sw, node('b', '', b.name), node('span', 'what', behaviourDoes(b) || b.kind));
      list.append(li);
      rows?.set(b.name, li);
    }
    for (const o of info.observations) {
      const li = node('li');
      const value = node('span', 'value', '?');
      li.append(node('b', '', o.name), value, node('span', 'what', o.description || '(no description)'));
      obs.append(li);
      orows?.set(o.name, value);
    }
  };
  fillKey(keyBehaviours, keyObservations, behaviourRows, observationRows);
  key.append(node('h3', '', 'Behaviours'), keyBehaviours, node('h3', '', 'Observations'), keyObservations);
  // The same key inside the automaton's panel, for when it takes the whole page.
  const autKeyB = node('ul', 'key-behaviours'), autKeyO = node('ul', 'key-observations');
  const autObservationRows = new Map();
  fillKey(autKeyB, autKeyO, null, autObservationRows);
  autKey.append(node('h3', '', 'Behaviours'), autKeyB, node('h3', '', 'Observations'), autKeyO);
  const explain = node('div', 'explain', 'Click the timeline or a line of the log for the planner\'s reason for a switch.');
  const log = node('ol', 'log');
  side.append(controls, key, node('h3', '', 'The planner\'s reason'), explain, node('h3', '', 'Log'), log);

  root.append(head, top, topGutter, charts, side);
  container.append(root);

  const pickable = new Set(info.scene?.bodies?.filter((b) => b.wipeable).map((b) => b.name) ?? []);
  const view = createView(canvas, { onPick, pickable, workspace: info.workspace ?? null, legend: viewKey });
  const automaton = await createAutomaton(svg, info.automaton, info.behaviours);
  zoomIn.onclick = () => automaton.zoomBy(0.7);
  zoomOut.onclick = () => automaton.zoomBy(1 / 0.7);
  fitButton.onclick = () => automaton.fit();
  followButton.onclick = () => { automaton.follow(); if (current) automaton.update(current, restricted(), labels()); };
  let notes = { switches: [], events: [], reaches: [] };
  let frames = [];
  let logVersion = -1;
  let current = null;
  let explained = null;
  const plots = createPlots(charts, { lanes: [behaviourKeys(info.behaviours, colours)], span, syncKey: `run${index}`, onPickTime: (t) => explainAt(t) });
  function resizePanels() { view.render(); automaton.resized(); }
  // The whole page shows the whole automaton; back in its panel, the view it had.
  let before = null;
  enlargeable(autBox, autBig, (on) => {
    if (on) { before = automaton.viewBox(); automaton.fit(); } else if (before) automaton.restore(before);
    else automaton.resized();
  });
  enlargeable(viewBox, viewBig, () => view.render());

  function explainSwitch(sw) {
    explained = sw;
    explain.replaceChildren();
    if (!sw) { explain.append('No switch there.'); return; }
    const add = (label, value) => { const p = node('div', 'line'); p.append(node('b', '', `${label}: `), value); explain.append(p); };
    explain.append(node('h3', '', `t = ${fixed(sw.t)} s: ${sw.from ?? '—'} → ${sw.to}`));
    add('to', behaviourLabel(byName.get(sw.to) ?? { name: sw.to, kind: sw.to === 'hold' ? 'hold' : '' }, sw.to));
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
      ...notes.events.map((e) => ({ t: e.t, text: `event: ${e.text}${e.no_effect ? ` (no effect: ${e.no_effect})` : ''}` })),
    ].sort((a, b) => b.t - a.t);
    log.replaceChildren(...items.slice(0, 400).map((it) => {
      const li = node('li', it.sw ? 'switch' : 'event', `t=${fixed(it.t)} s: ${it.text}`);
      if (it.sw) {
        li.onclick = () => explainSwitch(it.sw);
        li.style.setProperty('--c', colourOf(it.sw.to));
      }
      return li;
    }));
  }

  return {
    root, head, top, topGutter, charts, side, controls,
    // The frames (whole, or the history's samples) the plots and the trails draw, with
    // the notes they carry.
    setFrames(newFrames, newNotes, { plot = true } = {}) {
      const grew = newNotes !== notes || newNotes.version !== logVersion;
      logVersion = newNotes.version;
      notes = newNotes;
      frames = newFrames;
      if (plot) plots.setData(frames, notes);
      if (grew) renderLog();
      if (explained && (grew || plot)) explainSwitch(explained);
    },
    // The run at one frame: every panel.
    show(frame, { now = null } = {}) {
      current = frame;
      time.textContent = fixed(frame.t);
      behaviour.textContent = frame.behaviour;
      const b = byName.get(frame.behaviour);
      does.textContent = frame.behaviour === 'hold' ? '(holding still)' : b ? `(${behaviourDoes(b)})` : '';
      behaviour.style.setProperty('--c', colourOf(frame.behaviour));
      plan.textContent = `${frame.status}, state ${frame.state} of a set of ${frame.state_set}`;
      for (const [name, li] of behaviourRows) li.classList.toggle('running', name === frame.behaviour);
      for (const rows of [observationRows, autObservationRows]) {
        for (const [name, cell] of rows) {
          const v = frame.sigma?.[name];
          cell.textContent = v ? 'true' : 'false';
          cell.className = `value ${v ? 'on' : 'off'}`;
        }
      }
      // The trails up to this frame (the tool drawn where it is now).
      const trail = trailOf(frames, frame.t, TRAIL_SECONDS);
      if (frames.length && frames[frames.length - 1].t < frame.t) { trail.tool.push(frame.x); trail.ref.push(frame.target); }
      const reach = b?.kind === 'reach' ? { epsilon: b.epsilon ?? notes.reaches.find((r) => r.behaviour === b.name)?.epsilon ?? 0 } : null;
      view.update(frame, { trail, reach });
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
    explainAt,
    redraw() { if (current) automaton.update(current, restricted(), labels()); },
    resize() { plots.resize(); resizePanels(); },
    view, automaton, plots,
    log, explain,
    frame: () => current,
  };
}

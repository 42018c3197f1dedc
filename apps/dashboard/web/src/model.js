// The page's pure functions: frames (live or recorded) to what the panels draw.
// No DOM here, so that `node --test` checks them (test/model.test.mjs).

// Fields a recording writes only when they change (recording.h); a reader carries
// them forward so that every frame is whole.
export const CARRIED = ['visuals', 'set', 'enabled', 'barriers'];

// Every frame whole: the carried fields copied (by reference) from the last frame
// that had them. The first frame must have them all.
export function fillForward(frames) {
  const last = {};
  return frames.map((f) => {
    const out = { ...f };
    for (const k of CARRIED) {
      if (k in f) last[k] = f[k];
      else if (k in last) out[k] = last[k];
    }
    return out;
  });
}

// The index of the last frame at or before t (0 when t is before the first).
export function frameIndexAt(frames, t) {
  let lo = 0, hi = frames.length - 1;
  if (hi < 0) return -1;
  if (t >= frames[hi].t) return hi;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (frames[mid].t <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}

// The notes the frames carry, gathered: switches and events in time order, and each
// reach in its latest state (a recording's end line has the final word on them).
export function collectNotes(frames, end = null) {
  const switches = [], events = [], reaches = new Map();
  for (const f of frames) {
    for (const s of f.switches ?? []) switches.push(s);
    for (const e of f.events ?? []) events.push(e);
    for (const r of f.reaches ?? []) reaches.set(r.i, r);
  }
  for (const r of end?.reaches ?? []) reaches.set(r.i, r);
  return { switches, events, reaches: [...reaches.values()].sort((a, b) => a.start - b.start) };
}

// The quantity families the plots draw: each a chart with its unit, and its series
// as functions of a frame (null where a quantity does not apply).
export const FAMILIES = [
  {
    id: 'barriers', title: 'Barriers', unit: 'm, m²',
    series: [
      // B of a plane or the workspace's walls is a distance (m), of a ball or a capsule a
      // difference of squares (m²); the chart shows the smallest.
      { label: 'safety B (smallest)', unit: 'm or m²', colour: '#2ca02c', of: (f) => (f.barrier >= 1e8 ? null : f.barrier) },
      { label: 'STL B(x,t)', unit: 'm²', colour: '#d62728', of: (f) => (f.stl_barrier !== 0 ? f.stl_barrier : null) },
    ],
  },
  {
    id: 'tracking', title: 'Tracking error', unit: 'm',
    series: [{ label: '√V = |x − x*|', unit: 'm', colour: '#1f77b4', of: (f) => (f.lyapunov > 0 ? Math.sqrt(f.lyapunov) : null) }],
  },
  {
    id: 'relaxation', title: 'CLF relaxation', unit: 'm²/s',
    series: [{ label: 'η', unit: 'm²/s', colour: '#ff7f0e', of: (f) => f.eta }],
  },
  {
    id: 'speed', title: 'Tool speed', unit: 'm/s',
    series: [{ label: '|ẋ|', unit: 'm/s', colour: '#9467bd', of: (f) => f.speed }],
  },
  {
    id: 'force', title: 'Contact force', unit: 'N',
    series: [{ label: '|F|', unit: 'N', colour: '#8c564b', of: (f) => f.contact_force }],
  },
  {
    id: 'people', title: 'Distance to people', unit: 'm',
    series: [{ label: 'nearest person', unit: 'm', colour: '#e377c2', of: (f) => f.person_distance ?? null }],
  },
];

// Columns for one family's chart: [times, series...] (uPlot's data layout).
export function familyColumns(family, frames) {
  const cols = [frames.map((f) => f.t)];
  for (const s of family.series) cols.push(frames.map((f) => { const v = s.of(f); return Number.isFinite(v) ? v : null; }));
  return cols;
}

// The behaviour timeline: runs of one behaviour as bands [from, to).
export function behaviourBands(frames) {
  const bands = [];
  for (const f of frames) {
    const last = bands[bands.length - 1];
    if (last && last.behaviour === f.behaviour) last.to = f.t;
    else {
      if (last) last.to = f.t;
      bands.push({ behaviour: f.behaviour, from: f.t, to: f.t });
    }
  }
  return bands;
}

// A label cut to `max` characters, with an ellipsis when cut.
export function abbreviate(label, max = 18) {
  const s = String(label);
  return s.length <= max ? s : `${s.slice(0, Math.max(1, max - 1))}…`;
}

// Pairs of boxes {x, y, w, h} that overlap (by more than `slack` in both axes).
export function overlappingPairs(boxes, slack = 0) {
  const pairs = [];
  for (let i = 0; i < boxes.length; ++i) {
    for (let j = i + 1; j < boxes.length; ++j) {
      const a = boxes[i], b = boxes[j];
      const dx = Math.min(a.x + a.w, b.x + b.w) - Math.max(a.x, b.x);
      const dy = Math.min(a.y + a.h, b.y + b.h) - Math.max(a.y, b.y);
      if (dx > slack && dy > slack) pairs.push([i, j]);
    }
  }
  return pairs;
}

// The automaton's edges merged per (from, to): one arrow per pair, its labels joined.
export function mergedEdges(automaton) {
  const byPair = new Map();
  for (const e of automaton.edges) {
    const key = `${e.from}-${e.to}`;
    const m = byPair.get(key);
    if (m) m.labels.push(e.label);
    else byPair.set(key, { key, from: e.from, to: e.to, labels: [e.label] });
  }
  return [...byPair.values()];
}

// A label's short form: in each cube, the negated behaviours left out (exactly one
// behaviour holds at a time, so its positive literal says it), e.g.
// "!a & b & !c & y & !z" -> "b & y & !z".
export function shortLabel(label, behaviours = []) {
  const drop = new Set(behaviours.map((b) => `!${b}`));
  return String(label).split(' | ').map((cube) => {
    const kept = cube.split(' & ').filter((l) => !drop.has(l.trim()));
    return kept.length ? kept.join(' & ') : cube;
  }).join(' | ');
}

// A label with each behaviour named with what it does, briefly: "a & w" with a bound to
// the motion wipe_left reads "a:wipe_left & w", a reach "c:reach stain". Names that say
// it already stay as they are. behaviours: the info's entries.
export function namedLabel(label, behaviours = []) {
  const does = new Map();
  for (const b of behaviours) {
    const what = b.kind === 'reach' ? `reach ${b.target ?? ''}`.trim() : b.kind === 'hold' ? 'hold' : b.motion;
    if (what && what !== b.name) does.set(b.name, what);
  }
  return String(label).replace(/[A-Za-z_][A-Za-z0-9_.]*/g, (w) => (does.has(w) ? `${w}:${does.get(w)}` : w));
}

// The ELK graph of an automaton: layered, left to right, one arrow per pair of states,
// arrows merged where they run together. Edge labels are not given room in the layout
// (the authors' 45-state, 308-edge automaton would take 8 times the area); the page
// puts each one on its arrow.
// Brandes-Köpf placement and polyline routing: 1–2 s for that automaton (network-simplex
// placement took 100 s, splines too).
export function elkGraph(automaton) {
  const edges = mergedEdges(automaton);
  return {
    id: 'root',
    layoutOptions: {
      'elk.algorithm': 'layered',
      'elk.direction': 'RIGHT',
      'elk.edgeRouting': 'POLYLINE',
      'elk.layered.mergeEdges': 'true',
      'elk.layered.nodePlacement.strategy': 'BRANDES_KOEPF',
      'elk.layered.spacing.nodeNodeBetweenLayers': '30',
      'elk.spacing.nodeNode': '12',
      'elk.spacing.edgeEdge': '3',
      'elk.spacing.edgeNode': '5',
      'elk.layered.spacing.edgeEdgeBetweenLayers': '3',
      'elk.layered.spacing.edgeNodeBetweenLayers': '5',
    },
    children: Array.from({ length: automaton.states }, (_, s) => ({ id: `s${s}`, width: 26, height: 26 })),
    edges: edges.map((e) => ({ id: `e${e.key}`, sources: [`s${e.from}`], targets: [`s${e.to}`] })),
  };
}

// The edges the plan takes: consecutive states of plan (a lasso: the walk, then
// where its loop closes), as "from-to" keys.
export function planEdges(plan) {
  const keys = new Set();
  for (let i = 1; i < plan.length; ++i) keys.add(`${plan[i - 1]}-${plan[i]}`);
  return keys;
}

// The reach a switch started (same behaviour, starting at the switch), if any.
export function reachOfSwitch(reaches, sw) {
  return reaches.find((r) => r.behaviour === sw.to && Math.abs(r.start - sw.t) < 0.0105) ?? null;
}

// A reach's outcome: met (with the margin to its deadline), missed, interrupted, or
// still running at time `now`.
export function reachOutcome(r, now = Infinity) {
  const due = r.start + r.deadline;
  if (r.reached_at >= 0 && r.reached_at <= due + 1e-9) return { verdict: 'met', margin: due - r.reached_at, due };
  if (r.interrupted) return { verdict: 'interrupted', margin: null, due };
  if (now > due || r.reached_at > due) return { verdict: 'missed', margin: due - (r.reached_at >= 0 ? r.reached_at : now), due };
  return { verdict: 'running', margin: null, due };
}

// The switch nearest to time t (within `within` seconds), or null.
export function switchNear(switches, t, within = 0.5) {
  let best = null;
  for (const s of switches) if (Math.abs(s.t - t) <= within && (!best || Math.abs(s.t - t) < Math.abs(best.t - t))) best = s;
  return best;
}

// The live notes, kept as they come from /api/notes: switches and events appended,
// reaches by their number; at most `max` of each. `version` changes with every merge
// that added something (the log redraws then).
export class LiveNotes {
  constructor(max = 2000) { this.max = max; this.clear(); }
  clear() { this.switches = []; this.events = []; this.byReach = new Map(); this.reaches = []; this.version = 0; this.seq = 0; this.episode = null; }
  merge(reply) {
    if (reply.episode !== this.episode) { this.clear(); this.episode = reply.episode; }
    if (reply.seq <= this.seq) return false;
    this.seq = reply.seq;
    this.switches = this.switches.concat(reply.switches).slice(-this.max);
    this.events = this.events.concat(reply.events).slice(-this.max);
    for (const r of reply.reaches) this.byReach.set(r.i, r);
    while (this.byReach.size > this.max) this.byReach.delete(this.byReach.keys().next().value);
    this.reaches = [...this.byReach.values()].sort((a, b) => a.start - b.start);
    ++this.version;
    return true;
  }
}

// The fields of a frame the history keeps (what the plots, the timeline and the 3-D
// view's trails draw): the server's short samples (FrameMaker::Sample) have exactly these.
export const SAMPLE_KEYS = ['t', 'behaviour', 'state', 'status', 'barrier', 'stl_barrier', 'lyapunov', 'eta', 'speed', 'contact_force', 'person_distance', 'x', 'target', 'f_cmd'];
export const sampleOf = (frame) => Object.fromEntries(SAMPLE_KEYS.filter((k) => k in frame).map((k) => [k, frame[k]]));

// The live history: the episode from its start, as samples, at most `max` of them. When
// full, every other sample goes and the spacing kept between new ones doubles (the
// server's rule for /api/history, dashboard.h): the whole run stays, ever more thinly,
// in bounded memory. `last` is the latest frame, whole (its carried fields filled).
export class History {
  constructor(max = 8192) { this.max = Math.max(4, max); this.clear(); }
  clear() { this.frames = []; this.last = null; this.spacing = 0; this.episode = null; }
  // A frame of the stream; a time that goes back, or a new episode, is a reset.
  push(frame) {
    if (this.last && (frame.t < this.last.t || (frame.episode != null && frame.episode !== this.episode))) this.clear();
    if (frame.episode != null) this.episode = frame.episode;
    const whole = fillForward(this.last ? [this.last, frame] : [frame]).pop();
    this.last = whole;
    this.add(sampleOf(whole));
    return whole;
  }
  add(sample) {
    const back = this.frames[this.frames.length - 1];
    if (back && (sample.t <= back.t || sample.t - back.t < this.spacing - 1e-9)) return;
    if (this.frames.length >= this.max) this.thin();
    this.frames.push(sample);
  }
  thin() {
    const kept = this.frames.filter((_, i) => i % 2 === 0);
    const span = kept.length > 1 ? (kept[kept.length - 1].t - kept[0].t) / (kept.length - 1) : 0;
    this.spacing = Math.max(2 * this.spacing, span);
    this.frames = kept;
  }
  // The server's history of this episode (/api/history): its samples older than ours go
  // in front. A reply of another episode is dropped (the stream's frames say which).
  prepend(reply) {
    if (this.episode != null && reply.episode !== this.episode) return false;
    const first = this.frames.length ? this.frames[0].t : Infinity;
    const older = reply.samples.filter((s) => s.t < first);
    this.frames = older.concat(this.frames);
    this.spacing = Math.max(this.spacing, reply.spacing ?? 0);
    while (this.frames.length > this.max) this.thin();
    return true;
  }
}

// What a behaviour does, in words, from the info's entry: its motion (and the target it
// is moved onto), or its reach's target.
export function behaviourDoes(b) {
  if (!b) return '';
  if (b.kind === 'reach') return `reach ${b.target ?? 'its target'}${b.epsilon != null ? ` (ε ${Number(b.epsilon).toFixed(3)} m)` : ''}`;
  if (b.kind === 'hold') return 'hold still';
  if (b.motion) return `${b.motion}${b.at ? ` at ${b.at}` : ''}`;
  return 'a motion';
}
// A behaviour's label where room is short: its name and what it does ("a · wipe_left"),
// or the name alone when the name says it already.
export function behaviourLabel(b, name = b?.name) {
  if (name === 'hold') return 'hold';
  const does = behaviourDoes(b);
  return !does || does === name ? name : `${name} · ${does}`;
}

// The colours of the behaviours of every run shown, one Map (name → colour) per run:
// behaviours that do the same (the same motion, a reach to the same target) have the
// same colour in every run, whatever their names; hold is grey.
export const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2', '#17becf', '#bcbd22', '#7f7f7f'];
export function behaviourColours(lists) {
  const byWhat = new Map();
  return lists.map((list) => {
    const colours = new Map([['hold', '#a0a0a0']]);
    for (const b of list) {
      const what = behaviourDoes(b) || `name ${b.name}`;
      if (!byWhat.has(what)) byWhat.set(what, PALETTE[byWhat.size % PALETTE.length]);
      colours.set(b.name, byWhat.get(what));
    }
    return colours;
  });
}
// The timeline's entries for a run's behaviours (and hold): name, labels, colour.
export function behaviourKeys(list, colours) {
  return [...list, { name: 'hold', kind: 'hold' }].map((b) => ({ name: b.name, does: behaviourDoes(b) || b.name, label: behaviourLabel(b), short: b.name, colour: colours.get(b.name) ?? '#a0a0a0' }));
}
// The colours of the runs of a comparison: fixed, whatever they hold (A blue, B orange).
export const RUN_COLOURS = ['#1d4ed8', '#ea580c'];
export const RUN_NAMES = ['A', 'B'];

// Black or white text, whichever reads better on a background colour '#rrggbb'.
export function textOn(colour) {
  const v = parseInt(colour.slice(1), 16);
  const lum = (0.299 * ((v >> 16) & 255) + 0.587 * ((v >> 8) & 255) + 0.114 * (v & 255)) / 255;
  return lum > 0.6 ? '#111' : '#fff';
}

// Where the timeline writes each band's label: inside the part of the band that is in
// view ([left, right], pixels), centred there, the longest of `texts(band)` that fits
// with a margin; none when none fits. px(t) maps a time to pixels, width(text) measures.
export function bandLabels(bands, px, left, right, width, texts, margin = 4) {
  const out = [];
  for (const b of bands) {
    const x0 = Math.max(left, px(b.from)), x1 = Math.min(right, px(b.to));
    if (!(x1 - x0 > 2 * margin)) continue;
    const text = texts(b).find((t) => width(t) + 2 * margin <= x1 - x0);
    if (text) out.push({ band: b, text, x: (x0 + x1) / 2, x0, x1 });
  }
  return out;
}

// The tool's and the reference's paths over the `seconds` before time t (at most `max`
// points each, evenly thinned), from frames or samples with x and target.
export function trailOf(frames, t, seconds, max = 600) {
  const end = frameIndexAt(frames, t);
  if (end < 0) return { tool: [], ref: [] };
  let start = end;
  while (start > 0 && frames[start - 1].t >= t - seconds) --start;
  const step = Math.max(1, Math.ceil((end - start + 1) / max));
  const tool = [], ref = [];
  for (let i = start; i <= end; i += step) {
    if (frames[i].x) tool.push(frames[i].x);
    if (frames[i].target) ref.push(frames[i].target);
  }
  if ((end - start) % step !== 0) { tool.push(frames[end].x); ref.push(frames[end].target); }
  return { tool, ref };
}

// The index of the last x at or before t in an ascending array of times (0 before the
// first, -1 when empty).
export function indexAt(xs, t) {
  let lo = 0, hi = xs.length - 1;
  if (hi < 0) return -1;
  if (t >= xs[hi]) return hi;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (xs[mid] <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}

// The time window the plots show: the whole run (span null), or the `span` seconds
// that end at `end` (null: the latest, following it), or a range the user chose.
export function plotWindow(first, last, { span = null, end = null, custom = null } = {}) {
  if (custom) return { min: custom.min, max: custom.max };
  if (span == null) return { min: first, max: Math.max(last, first + 1) };
  const t1 = Math.min(last, end ?? last);
  const t0 = Math.max(first, t1 - span);
  return { min: t0, max: Math.max(t1, t0 + Math.min(span, 1)) };
}

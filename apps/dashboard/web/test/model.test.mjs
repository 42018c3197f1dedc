// Unit tests of the page's pure functions (src/model.js), run by `make test` with
// Node's own test runner: node --test test/
import { test } from 'node:test';
import assert from 'node:assert/strict';
import ELK from 'elkjs/lib/elk.bundled.js';
import {
  fillForward, frameIndexAt, collectNotes, familyColumns, FAMILIES, behaviourBands, abbreviate,
  shortLabel, overlappingPairs, mergedEdges, elkGraph, planEdges, reachOfSwitch, reachOutcome,
  switchNear, History, LiveNotes, behaviourDoes, behaviourLabel, namedLabel, behaviourColours, textOn,
  bandLabels, trailOf, plotWindow, indexAt,
} from '../src/model.js';

const frame = (t, extra = {}) => ({ t, behaviour: 'a', barrier: 0.1, stl_barrier: 0, lyapunov: 0.04, eta: 0, speed: 0.1, contact_force: 0, person_distance: null, plan: [0], ...extra });

test('fillForward carries the fields a recording writes only when they change', () => {
  const v1 = [{ shape: 'box' }], v2 = [{ shape: 'disc' }];
  const frames = fillForward([
    frame(0, { visuals: v1, set: [0], enabled: [[0, 0]] }),
    frame(0.01),
    frame(0.02, { visuals: v2 }),
    frame(0.03, { set: [0, 1] }),
  ]);
  assert.equal(frames[1].visuals, v1);
  assert.deepEqual(frames[1].set, [0]);
  assert.equal(frames[2].visuals, v2);
  assert.deepEqual(frames[2].enabled, [[0, 0]]);
  assert.equal(frames[3].visuals, v2);
  assert.deepEqual(frames[3].set, [0, 1]);
  assert.ok(!('set' in fillForward([frame(0)])[0]), 'nothing is made up when the first frame lacks a field');
});

test('frameIndexAt finds the last frame at or before a time', () => {
  const frames = [0, 0.5, 1, 1, 2].map((t) => frame(t));
  assert.equal(frameIndexAt(frames, -1), 0);
  assert.equal(frameIndexAt(frames, 0), 0);
  assert.equal(frameIndexAt(frames, 0.49), 0);
  assert.equal(frameIndexAt(frames, 0.5), 1);
  assert.equal(frameIndexAt(frames, 1.5), 3);
  assert.equal(frameIndexAt(frames, 99), 4);
  assert.equal(frameIndexAt([], 1), -1);
  // Against a linear scan, on random times.
  const many = [];
  for (let t = 0; t < 50; t += Math.random() * 0.3) many.push(frame(t));
  for (let k = 0; k < 200; ++k) {
    const t = Math.random() * 55 - 2;
    let want = 0;
    many.forEach((f, i) => { if (f.t <= t) want = i; });
    assert.equal(frameIndexAt(many, t), want, `t = ${t}`);
  }
});

test('collectNotes gathers switches and events in order and keeps the latest word on each reach', () => {
  const frames = [
    frame(0, { switches: [{ t: 0, to: 'a' }], events: [{ t: 0, text: 'choose left' }] }),
    frame(1, { reaches: [{ i: 0, start: 1, reached_at: -1 }] }),
    frame(2, { switches: [{ t: 2, to: 'c' }], reaches: [{ i: 0, start: 1, reached_at: 1.5 }] }),
  ];
  const n = collectNotes(frames);
  assert.deepEqual(n.switches.map((s) => s.t), [0, 2]);
  assert.equal(n.events.length, 1);
  assert.equal(n.reaches.length, 1);
  assert.equal(n.reaches[0].reached_at, 1.5);
  const end = collectNotes(frames, { reaches: [{ i: 0, start: 1, reached_at: 1.4 }] });
  assert.equal(end.reaches[0].reached_at, 1.4, "the end line's reaches win");
});

test('familyColumns gives uPlot columns in SI units, with gaps where a quantity does not apply', () => {
  const byId = Object.fromEntries(FAMILIES.map((f) => [f.id, f]));
  const frames = [frame(0, { lyapunov: 0.0004, stl_barrier: 0.2, person_distance: 0.5 }), frame(1, { barrier: 1e9 })];
  const tracking = familyColumns(byId.tracking, [...frames, frame(2, { lyapunov: 0 })]);
  assert.deepEqual(tracking[0], [0, 1, 2]);
  assert.ok(Math.abs(tracking[1][0] - 0.02) < 1e-12, '√V is the tracking error in m');
  assert.equal(tracking[1][2], null, 'no nominal motion (V = 0) is a gap');
  const barriers = familyColumns(byId.barriers, frames);
  assert.equal(barriers[1][1], null, 'no barrier (1e9) is a gap, not a spike');
  assert.equal(barriers[2][0], 0.2);
  assert.equal(barriers[2][1], null, 'no STL reach running is a gap');
  assert.deepEqual(familyColumns(byId.people, frames)[1], [0.5, null]);
  for (const f of FAMILIES) for (const s of f.series) assert.ok(s.unit, `${f.id}: ${s.label} has a unit`);
});

test('behaviourBands merges runs of one behaviour', () => {
  const frames = ['a', 'a', 'b', 'b', 'b', 'a'].map((b, i) => frame(i, { behaviour: b }));
  assert.deepEqual(behaviourBands(frames), [
    { behaviour: 'a', from: 0, to: 2 }, { behaviour: 'b', from: 2, to: 5 }, { behaviour: 'a', from: 5, to: 5 },
  ]);
  assert.deepEqual(behaviourBands([]), []);
});

test('labels are shortened', () => {
  assert.equal(abbreviate('short'), 'short');
  assert.equal(abbreviate('a & b & c & d & e & f', 8), 'a & b &…');
  assert.equal(abbreviate('a & b & c & d & e & f', 8).length, 8);
  assert.equal(shortLabel('!a & b & !c & y & !z', ['a', 'b', 'c']), 'b & y & !z');
  assert.equal(shortLabel('!a & !b | a & y', ['a', 'b']), '!a & !b | a & y', 'a cube of negated behaviours only stays whole');
});

test('overlappingPairs finds boxes that overlap, and only those', () => {
  const boxes = [{ x: 0, y: 0, w: 10, h: 10 }, { x: 10, y: 0, w: 10, h: 10 }, { x: 5, y: 5, w: 10, h: 10 }];
  assert.deepEqual(overlappingPairs(boxes), [[0, 2], [1, 2]]);
  assert.deepEqual(overlappingPairs(boxes.slice(0, 2)), [], 'touching is not overlapping');
});

test('mergedEdges makes one arrow per pair of states', () => {
  const a = { states: 2, edges: [{ from: 0, to: 1, label: 'x' }, { from: 0, to: 1, label: 'y' }, { from: 1, to: 1, label: 'true' }] };
  const m = mergedEdges(a);
  assert.equal(m.length, 2);
  assert.deepEqual(m[0].labels, ['x', 'y']);
  assert.deepEqual([...planEdges([0, 1, 1])], ['0-1', '1-1']);
});

test('ELK lays out an automaton of 60 states with no two states overlapping', async () => {
  // A random automaton of 60 states and 4 edges per state, labelled like the planner's.
  let seed = 7;
  const rand = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
  const edges = [];
  for (let s = 0; s < 60; ++s) for (let k = 0; k < 4; ++k) edges.push({ from: s, to: Math.floor(rand() * 60), label: `!a & b & ${rand() < 0.5 ? '!' : ''}y` });
  const automaton = { states: 60, initial: 0, accepting: Array.from({ length: 60 }, (_, s) => s % 7 === 0), edges };
  const g = await new ELK().layout(elkGraph(automaton));
  assert.equal(g.children.length, 60);
  const boxes = g.children.map((n) => ({ x: n.x, y: n.y, w: n.width, h: n.height }));
  for (const b of boxes) assert.ok(Number.isFinite(b.x) && Number.isFinite(b.y));
  assert.deepEqual(overlappingPairs(boxes), []);
  assert.ok(g.edges.every((e) => e.sections?.length > 0), 'every edge is routed');
});

test('a switch finds the reach it started, and the reach its outcome', () => {
  const reaches = [{ i: 0, behaviour: 'sp', start: 25.3, deadline: 2, reached_at: 26.9, interrupted: false }];
  const sw = { t: 25.3, to: 'sp' };
  assert.equal(reachOfSwitch(reaches, sw), reaches[0]);
  assert.equal(reachOfSwitch(reaches, { t: 20, to: 'sp' }), null);
  const met = reachOutcome(reaches[0]);
  assert.equal(met.verdict, 'met');
  assert.ok(Math.abs(met.margin - 0.4) < 1e-9);
  assert.equal(reachOutcome({ start: 0, deadline: 1, reached_at: -1, interrupted: false }, 0.5).verdict, 'running');
  assert.equal(reachOutcome({ start: 0, deadline: 1, reached_at: -1, interrupted: false }, 2).verdict, 'missed');
  assert.equal(reachOutcome({ start: 0, deadline: 1, reached_at: 1.5, interrupted: false }).verdict, 'missed');
  assert.equal(reachOutcome({ start: 0, deadline: 1, reached_at: -1, interrupted: true }, 0.5).verdict, 'interrupted');
  assert.equal(switchNear([{ t: 1 }, { t: 2 }], 1.8).t, 2);
  assert.equal(switchNear([{ t: 1 }], 5), null);
});

test('History keeps the episode from its start, thinned within its bound, and starts again on a reset', () => {
  const h = new History(8);
  h.push(frame(0, { visuals: [1], set: [0], enabled: [], episode: 0, x: [0, 0, 0], target: [1, 0, 0] }));
  for (let k = 1; k <= 30; ++k) h.push(frame(k * 0.1, { episode: 0, x: [k, 0, 0] }));
  assert.ok(h.frames.length <= 8, `at most 8 samples (${h.frames.length})`);
  assert.equal(h.frames[0].t, 0, 'the first sample stays');
  assert.ok(Math.abs(h.frames[h.frames.length - 1].t - 3) < 0.25, 'the latest is near the present');
  assert.ok(h.spacing > 0, 'thinned: a spacing between samples');
  for (let i = 1; i < h.frames.length; ++i) assert.ok(h.frames[i].t > h.frames[i - 1].t);
  assert.deepEqual(h.last.visuals, [1], 'the latest frame is whole (carried forward)');
  assert.ok(!('visuals' in h.frames[3]) && !('joints' in h.frames[3]), 'a sample keeps only what the plots and trails draw');
  h.push(frame(3.1, { episode: 0 }));
  h.push(frame(3.1, { episode: 0 }));
  assert.equal(h.frames.filter((f) => f.t === 3.1).length <= 1, true, 'a paused time is kept once');
  h.push(frame(0, { visuals: [2], set: [0], enabled: [], episode: 1 }));
  assert.equal(h.frames.length, 1, 'a new episode is a reset');
  assert.equal(h.episode, 1);
});

test('History puts the server\'s older samples in front, for its own episode only', () => {
  const h = new History(100);
  for (let k = 50; k <= 60; ++k) h.push(frame(k * 0.1, { episode: 3 }));
  assert.ok(!h.prepend({ episode: 2, spacing: 0, samples: [frame(0)] }), 'another episode is dropped');
  assert.ok(h.prepend({ episode: 3, spacing: 0, samples: Array.from({ length: 55 }, (_, k) => frame(k * 0.1)) }));
  assert.equal(h.frames[0].t, 0, 'from the run\'s start');
  const ts = h.frames.map((f) => f.t);
  assert.deepEqual(ts, [...ts].sort((a, b) => a - b), 'in order');
  assert.equal(new Set(ts.map((t) => t.toFixed(3))).size, ts.length, 'no time twice');
  const small = new History(16);
  small.push(frame(10, { episode: 0 }));
  small.prepend({ episode: 0, spacing: 0, samples: Array.from({ length: 100 }, (_, k) => frame(k * 0.1)) });
  assert.ok(small.frames.length <= 16, 'within its bound');
  assert.equal(small.frames[0].t, 0);
});

test('what a behaviour does, named in labels and edge labels', () => {
  const bs = [{ name: 'a', kind: 'motion', motion: 'wipe_left' }, { name: 'c', kind: 'reach', target: 'stain', epsilon: 0.05 }, { name: 'd', kind: 'motion', motion: 'wipe_stain', at: 'stain' }, { name: 'wipe', kind: 'motion', motion: 'wipe' }];
  assert.equal(behaviourDoes(bs[0]), 'wipe_left');
  assert.equal(behaviourDoes(bs[1]), 'reach stain (ε 0.050 m)');
  assert.equal(behaviourDoes(bs[2]), 'wipe_stain at stain');
  assert.equal(behaviourLabel(bs[0]), 'a · wipe_left');
  assert.equal(behaviourLabel(bs[3]), 'wipe', 'a name that says it already');
  assert.equal(behaviourLabel(null, 'hold'), 'hold');
  assert.equal(namedLabel('a & w | c & !z', bs), 'a:wipe_left & w | c:reach stain & !z');
  assert.equal(namedLabel('wipe & x', bs), 'wipe & x');
});

test('behaviourColours: what a behaviour does has one colour in every run; textOn picks a readable ink', () => {
  const [a, b] = behaviourColours([
    [{ name: 'wleft', kind: 'motion', motion: 'wipe_left' }, { name: 'sp', kind: 'reach', target: 'stain', epsilon: 0.05 }],
    [{ name: 'a', kind: 'motion', motion: 'wipe_left' }, { name: 'z', kind: 'motion', motion: 'dance' }, { name: 'c', kind: 'reach', target: 'stain', epsilon: 0.05 }],
  ]);
  assert.equal(a.get('hold'), '#a0a0a0');
  assert.equal(a.get('wleft'), b.get('a'), 'the same motion, the same colour');
  assert.equal(a.get('sp'), b.get('c'), 'a reach to the same target, the same colour');
  assert.equal(new Set([b.get('a'), b.get('z'), b.get('c')]).size, 3);
  assert.equal(textOn('#ffffff'), '#111');
  assert.equal(textOn('#1f77b4'), '#fff');
});

test('bandLabels puts each label inside the visible part of its own band, or none', () => {
  const bands = [{ behaviour: 'a', from: 0, to: 10 }, { behaviour: 'b', from: 10, to: 10.5 }, { behaviour: 'c', from: 10.5, to: 30 }];
  const px = (t) => t * 10;  // 10 px a second
  const width = (s) => s.length * 6;
  const texts = (b) => [`${b.behaviour} · a long motion name`, b.behaviour];
  // In view: 50..250 px (5 s to 25 s).
  const labels = bandLabels(bands, px, 50, 250, width, texts);
  assert.deepEqual(labels.map((l) => l.band.behaviour), ['a', 'c'], 'no label where the band is too narrow');
  for (const l of labels) {
    assert.ok(l.x0 >= 50 && l.x1 <= 250, 'within the view');
    assert.ok(l.x - width(l.text) / 2 >= l.x0 && l.x + width(l.text) / 2 <= l.x1, `${l.text} inside its band`);
  }
  assert.equal(labels[0].text, 'a', 'the short label where the long one does not fit (50 px visible)');
  assert.equal(labels[1].text, 'c · a long motion name');
  assert.equal(bandLabels(bands, px, 400, 600, width, texts).length, 0, 'none out of view');
});

test('trailOf takes the recent path up to a time, thinned', () => {
  const frames = Array.from({ length: 2001 }, (_, k) => frame(k * 0.01, { x: [k, 0, 0], target: [0, k, 0] }));
  const t = trailOf(frames, 15.001, 5, 100);
  assert.ok(t.tool.length <= 102 && t.tool.length >= 90);
  assert.deepEqual(t.tool[t.tool.length - 1], [1500, 0, 0], 'it ends at the time asked');
  assert.ok(t.tool[0][0] >= 999 && t.tool[0][0] <= 1010, 'it starts the seconds before');
  assert.equal(t.ref.length, t.tool.length);
  assert.deepEqual(trailOf([], 1, 5), { tool: [], ref: [] });
});

test('plotWindow: the whole run, the last seconds followed, scrolled back, or chosen', () => {
  assert.deepEqual(plotWindow(0, 100), { min: 0, max: 100 });
  assert.deepEqual(plotWindow(0, 100, { span: 30 }), { min: 70, max: 100 });
  assert.deepEqual(plotWindow(0, 100, { span: 30, end: 40 }), { min: 10, max: 40 });
  assert.deepEqual(plotWindow(0, 100, { span: 30, end: 10 }), { min: 0, max: 10 });
  assert.deepEqual(plotWindow(0, 5, { span: 30 }), { min: 0, max: 5 });
  assert.deepEqual(plotWindow(0, 100, { span: 30, custom: { min: 3, max: 4 } }), { min: 3, max: 4 });
  assert.equal(indexAt([0, 1, 2, 3], 2.5), 2);
  assert.equal(indexAt([0, 1, 2, 3], -1), 0);
  assert.equal(indexAt([], 1), -1);
});

test('LiveNotes merges replies of /api/notes once each, and starts again with a new episode', () => {
  const n = new LiveNotes(3);
  assert.ok(n.merge({ episode: 0, seq: 2, switches: [{ t: 0 }], events: [{ t: 0 }], reaches: [] }));
  assert.ok(!n.merge({ episode: 0, seq: 2, switches: [{ t: 0 }], events: [], reaches: [] }), 'a reply seen already adds nothing');
  assert.equal(n.switches.length, 1);
  const v = n.version;
  n.merge({ episode: 0, seq: 9, switches: [{ t: 1 }, { t: 2 }, { t: 3 }], events: [], reaches: [{ i: 0, start: 1, reached_at: -1 }] });
  assert.deepEqual(n.switches.map((s) => s.t), [1, 2, 3], 'at most max kept, the latest');
  assert.ok(n.version > v);
  n.merge({ episode: 0, seq: 10, switches: [], events: [], reaches: [{ i: 0, start: 1, reached_at: 1.5 }] });
  assert.equal(n.reaches.length, 1);
  assert.equal(n.reaches[0].reached_at, 1.5, 'a reach is replaced by its later state');
  n.merge({ episode: 1, seq: 11, switches: [{ t: 0 }], events: [], reaches: [] });
  assert.deepEqual(n.switches.map((s) => s.t), [0], 'a reset starts the notes again');
});

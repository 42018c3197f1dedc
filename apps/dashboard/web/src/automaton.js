// The automaton, laid out by ELK (elkjs: layered, left to right): states as
// circles (accepting ones doubled), one arrow per pair of states, labelled with its
// cube shortened (the negated behaviours left out, each behaviour named with what it
// does, "a:wipe_left", cut to 30 characters) halfway along it; the labels of the plan's
// arrows always show, the others when the arrow is hovered or `labels` is on; the full
// label is the arrow's tooltip. Each frame marks the committed state, the consistent
// state set and the planned lasso; with `restricted`, only the edges enabled under the
// current σu are drawn. The wheel zooms (about the pointer), dragging pans, zoomBy and
// fit serve the panel's buttons; `resized` keeps the view when the panel grows to the
// whole page. ELK runs in a web worker (elk-worker.min.js, served beside the page), so
// that the page goes on drawing while a large automaton is laid out.
import ELK from 'elkjs/lib/elk-api.js';
import { elkGraph, mergedEdges, planEdges, abbreviate, shortLabel, namedLabel } from './model.js';

const NS = 'http://www.w3.org/2000/svg';
const el = (name, attrs = {}) => {
  const e = document.createElementNS(NS, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  return e;
};
const text = (name, attrs, content) => { const e = el(name, attrs); e.textContent = content; return e; };

// behaviours: the info's entries ({name, kind, motion, target, ...}).
export async function createAutomaton(svg, automaton, behaviours = []) {
  const names = behaviours.map((b) => b.name);
  const elk = new ELK({ workerUrl: 'elk-worker.min.js' });
  const graph = await elk.layout(elkGraph(automaton));
  elk.terminateWorker();
  svg.replaceChildren();
  const defs = el('defs');
  const marker = el('marker', { id: `arrow-${svg.id}`, viewBox: '0 0 10 10', refX: '9', refY: '5', markerWidth: '6', markerHeight: '6', orient: 'auto-start-reverse' });
  marker.append(el('path', { d: 'M 0 0 L 10 5 L 0 10 z', fill: 'context-stroke' }));
  defs.append(marker);
  svg.append(defs);
  const world = el('g');
  svg.append(world);
  const W = graph.width + 20, H = graph.height + 20;
  let view = { x: -10, y: -10, w: W, h: H };
  let lastScreen = null;  // the panel's size when the view was set
  const setView = () => { lastScreen = screen(); svg.setAttribute('viewBox', `${view.x} ${view.y} ${view.w} ${view.h}`); };
  // The whole automaton when it fits at a readable scale (node labels of 11 px at
  // least 0.6 of that); else life size, following the committed state.
  const screen = () => ({ w: svg.clientWidth || 600, h: svg.clientHeight || 400 });
  const fitScale = () => Math.min(screen().w / W, screen().h / H);
  let follow = fitScale() < 0.6;
  function fit() {
    const k = Math.min(1.4, fitScale());  // a small automaton is not blown up
    view = { x: -10 - (screen().w / k - W) / 2, y: -10 - (screen().h / k - H) / 2, w: screen().w / k, h: screen().h / k };
    setView();
  }
  function centre(s) {
    const b = boxes[s];
    if (!b) return;
    const { w, h } = screen();
    view = { x: b.x + b.w / 2 - w / 2, y: b.y + b.h / 2 - h / 2, w, h };
    setView();
  }
  const inView = (s) => { const b = boxes[s]; return b && b.x >= view.x && b.y >= view.y && b.x + b.w <= view.x + view.w && b.y + b.h <= view.y + view.h; };

  const edges = mergedEdges(automaton);
  const edgeEls = new Map();
  graph.edges.forEach((g, i) => {
    const e = edges[i];
    const group = el('g', { class: 'edge' });
    const title = text('title', {}, `${e.from} → ${e.to}: ${namedLabel(e.labels.join(' | '), behaviours)}`);
    const paths = [];
    for (const s of g.sections ?? []) {
      const pts = [s.startPoint, ...(s.bendPoints ?? []), s.endPoint];
      const path = el('path', { d: `M ${pts.map((p) => `${p.x} ${p.y}`).join(' L ')}`, 'marker-end': `url(#arrow-${svg.id})` });
      group.append(path);
      paths.push(path);
    }
    group.append(title);
    world.append(group);
    // The label halfway along the arrow's last section (the part that is its own).
    const last = paths[paths.length - 1];
    if (last) {
      const mid = last.getPointAtLength(last.getTotalLength() / 2);
      group.append(text('text', { x: mid.x, y: mid.y - 2, class: 'edge-label' }, abbreviate(namedLabel(shortLabel(e.labels.join(' | '), names), behaviours), 30)));
    }
    edgeEls.set(e.key, group);
  });
  const nodeEls = [];
  const boxes = [];
  for (const n of graph.children) {
    const s = Number(n.id.slice(1));
    const cx = n.x + n.width / 2, cy = n.y + n.height / 2;
    const g = el('g', { class: `state${automaton.accepting[s] ? ' accepting' : ''}`, 'data-state': String(s) });
    if (automaton.accepting[s]) g.append(el('circle', { cx, cy, r: n.width / 2 + 2, class: 'ring' }));
    g.append(el('circle', { cx, cy, r: n.width / 2 - 1 }));
    g.append(text('text', { x: cx, y: cy + 4, class: 'state-label' }, String(s)));
    g.append(text('title', {}, `state ${s}${automaton.accepting[s] ? ' (accepting)' : ''}${s === automaton.initial ? ' (initial)' : ''}`));
    world.append(g);
    nodeEls[s] = g;
    boxes[s] = { x: n.x, y: n.y, w: n.width, h: n.height };
  }
  let fitted = !follow;
  if (follow) centre(automaton.initial); else fit();

  // Zoom with the wheel (about the pointer) or the buttons (about the centre), pan by
  // dragging; at most 8 times life size, at least the whole automaton twice over.
  function zoomBy(k, fx = 0.5, fy = 0.5) {
    const s = screen();
    const w = Math.max(s.w / 8, Math.min(Math.max(W, H * s.w / s.h) * 2, view.w * k));
    const h = w * view.h / view.w;
    view = { x: view.x + (view.w - w) * fx, y: view.y + (view.h - h) * fy, w, h };
    follow = false;
    fitted = false;
    setView();
  }
  svg.addEventListener('wheel', (e) => {
    e.preventDefault();
    const r = svg.getBoundingClientRect();
    zoomBy(e.deltaY < 0 ? 0.8 : 1.25, (e.clientX - r.left) / r.width, (e.clientY - r.top) / r.height);
  }, { passive: false });
  let pan = null;
  svg.addEventListener('pointerdown', (e) => { pan = { x: e.clientX, y: e.clientY }; });
  svg.addEventListener('pointerup', () => { pan = null; });
  svg.addEventListener('pointermove', (e) => {
    if (!pan) return;
    const r = svg.getBoundingClientRect();
    view.x -= (e.clientX - pan.x) * view.w / r.width;
    view.y -= (e.clientY - pan.y) * view.h / r.height;
    pan = { x: e.clientX, y: e.clientY };
    follow = false;
    fitted = false;
    setView();
  });

  let shown = '';
  return {
    // Marks a frame's committed state, state set, plan and enabled edges.
    update(frame, restricted, labels = false) {
      svg.classList.toggle('all-labels', labels);
      const key = `${frame.state}|${frame.set}|${frame.plan}|${restricted}|${frame.enabled?.join(';')}`;
      if (key === shown) return;
      shown = key;
      if (follow && !inView(frame.state)) centre(frame.state);
      const inSet = new Set(frame.set ?? []);
      const onPlan = new Set(frame.plan);
      nodeEls.forEach((g, s) => {
        g.classList.toggle('committed', s === frame.state);
        g.classList.toggle('in-set', inSet.has(s));
        g.classList.toggle('on-plan', onPlan.has(s) && s !== frame.state);
      });
      const enabled = new Set((frame.enabled ?? []).map(([a, b]) => `${a}-${b}`));
      const plan = planEdges(frame.plan);
      for (const [k, g] of edgeEls) {
        g.classList.toggle('enabled', enabled.has(k));
        g.classList.toggle('on-plan', plan.has(k));
        g.classList.toggle('hidden', restricted && !enabled.has(k));
      }
    },
    fit() { follow = false; fitted = true; fit(); },
    follow() { follow = true; fitted = false; shown = ''; },
    zoomBy(k) { fitted = false; zoomBy(k); },
    // The panel changed size: the whole automaton again if it was shown whole, else the
    // same centre at the same scale.
    resized() {
      if (fitted) { fit(); return; }
      const s = screen(), k = lastScreen.w / view.w;
      const cx = view.x + view.w / 2, cy = view.y + view.h / 2;
      view = { x: cx - s.w / k / 2, y: cy - s.h / k / 2, w: s.w / k, h: s.h / k };
      setView();
    },
    // A view kept by viewBox(), and whether it followed the state then.
    restore(v) { view = { x: v.x, y: v.y, w: v.w, h: v.h }; follow = v.follow; fitted = v.fitted; setView(); this.resized(); },
    // For tests: pixels per layout unit, and the part of the layout in view.
    scale() { return screen().w / view.w; },
    viewBox() { return { ...view, follow, fitted }; },
    // For tests: the laid-out node boxes (ELK's coordinates) and the node labels as drawn.
    layout() {
      return {
        states: automaton.states,
        boxes,
        labels: nodeEls.map((g) => { const b = g.querySelector('.state-label').getBoundingClientRect(); return { x: b.x, y: b.y, w: b.width, h: b.height }; }),
        committed: nodeEls.findIndex((g) => g.classList.contains('committed')),
        inSet: nodeEls.flatMap((g, s) => (g.classList.contains('in-set') ? [s] : [])),
        planEdges: [...edgeEls].filter(([, g]) => g.classList.contains('on-plan')).map(([k]) => k),
        hiddenEdges: [...edgeEls.values()].filter((g) => g.classList.contains('hidden')).length,
        edges: edgeEls.size,
      };
    },
  };
}

// The plots (uPlot) and the behaviour timeline of one run, or of two runs overlaid on
// the same axes (a comparison: each run in its fixed colour, its second quantity of a
// chart dashed, its own lane on the timeline).
//
// The timeline comes first: behaviours as bands, each labelled inside its visible part
// with its name and what it does when there is room (its name alone otherwise), events
// (▼) and switches (|) as markers, a colour legend under it. Then one chart per quantity
// family with its unit, in a grid, each plot at least 150 px tall (drag the bar under
// the grid for taller ones); time in seconds on every x axis, the values under the
// cursor in each legend. Every chart shares the cursor and the x range. The window bar
// chooses what time they show: the last 10 s, 30 s or 2 min (following the latest live,
// or scrolled back with the slider) or the whole run; drag to zoom (x), the wheel to
// zoom, shift+wheel to pan, double-click to go back to the window. A "now" line marks
// the replay's time. Clicking the timeline picks the time (an explanation of the
// switch nearest to it), in the lane clicked.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { FAMILIES, familyColumns, behaviourBands, bandLabels, indexAt, plotWindow, textOn, RUN_COLOURS, RUN_NAMES } from './model.js';

const fmt = (digits) => (u, v) => (v == null ? '—' : Number(v).toPrecision(digits));
const node = (tag, className, text) => {
  const e = document.createElement(tag);
  if (className) e.className = className;
  if (text !== undefined) e.textContent = text;
  return e;
};
const SPANS = [[10, '10 s'], [30, '30 s'], [120, '2 min'], [null, 'whole run']];
const AXIS_X = 34;  // px of the time axis under each plot

// lanes: per run, its behaviours [{name, does, label (long), short, colour}]
// (behaviourKeys) for the bands and the legend; runLabels: the runs' names in the
// legend (a comparison).
export function createPlots(container, { lanes = [[]], runLabels = [], onPickTime = null, syncKey = 'rtlplan', span = null, chartHeight = 226 } = {}) {
  const runs = lanes.length;
  const colour = lanes.map((l) => new Map(l.map((b) => [b.name, b.colour])));
  const texts = lanes.map((l) => new Map(l.map((b) => [b.name, [b.label, b.short ?? b.name]])));
  const colourOf = (b, r = 0) => colour[r].get(b) ?? '#a0a0a0';
  const charts = [];
  let now = null;         // the replay's time, s
  let data = Array.from({ length: runs }, () => ({ frames: [], notes: { switches: [], events: [] } }));
  const view = { span, end: null, custom: null };
  let syncing = false;
  let height = chartHeight;

  // The parts: the timeline, its legend and the window bar, then the grid of charts.
  const tlEl = node('div', 'chart timeline');
  const legend = node('div', 'timeline-legend');
  const bar = node('div', 'window-bar');
  const grid = node('div', 'plots-grid');
  const gutter = node('div', 'gutter gutter-rows plots-gutter');
  gutter.title = 'drag to make the plots taller or shorter';
  container.append(tlEl, legend, bar, grid, gutter);

  // The colour legend: the behaviours (one entry per colour: in a comparison, what they
  // do and each run's name for it), the runs, the markers.
  const entries = new Map();
  lanes.forEach((l, r) => {
    for (const b of l) {
      const e = entries.get(b.colour) ?? { colour: b.colour, does: b.does, label: b.label, names: [] };
      e.names.push(runs > 1 ? `${b.name} (${RUN_NAMES[r]})` : b.name);
      entries.set(b.colour, e);
    }
  });
  for (const e of entries.values()) {
    const item = node('span', 'legend-item');
    const sw = node('span', 'swatch');
    sw.style.background = e.colour;
    const text = runs > 1 ? (e.does === e.names[0].split(' ')[0] ? e.names.join(', ') : `${e.does}: ${e.names.join(', ')}`) : e.label;
    item.append(sw, node('span', '', text));
    item.dataset.colour = e.colour;
    legend.append(item);
  }
  if (runs > 1) {
    for (let r = 0; r < runs; ++r) {
      const item = node('span', 'legend-item run-key');
      const sw = node('span', 'line-swatch');
      sw.style.borderColor = RUN_COLOURS[r];
      item.append(sw, node('b', '', `${RUN_NAMES[r]}`), node('span', '', runLabels[r] ?? ''));
      legend.append(item);
    }
    legend.append(node('span', 'legend-item', 'a chart\'s second quantity dashed'));
  }
  legend.append(node('span', 'legend-item marker', '▼ event'), node('span', 'legend-item marker', '| switch'));

  // The window bar.
  const spanButtons = SPANS.map(([s, label]) => {
    const b = node('button', '', label);
    b.dataset.span = String(s);
    b.onclick = () => { view.span = s; view.custom = null; apply(); };
    return b;
  });
  const scroll = node('input', 'scrollback');
  scroll.type = 'range';
  scroll.step = '0.01';
  scroll.title = 'scroll back: the end of the window';
  const latest = node('button', 'follow', 'latest');
  latest.title = 'follow the latest time';
  latest.onclick = () => { view.end = null; view.custom = null; apply(); };
  const shownRange = node('span', 'window-range');
  bar.append(node('span', 'window-label', 'window'), ...spanButtons, scroll, latest, shownRange);
  scroll.addEventListener('input', () => {
    const v = Number(scroll.value);
    view.end = v >= Number(scroll.max) - 1e-6 ? null : v;
    view.custom = null;
    apply();
  });

  const times = () => {
    let first = Infinity, last = -Infinity;
    for (const d of data) {
      if (!d.frames.length) continue;
      first = Math.min(first, d.frames[0].t);
      last = Math.max(last, d.frames[d.frames.length - 1].t);
    }
    return Number.isFinite(first) ? { first, last } : null;
  };
  function apply() {
    const r = times();
    if (!r) return;
    const w = plotWindow(r.first, r.last, view);
    for (const c of charts) if (c.scales.x.min !== w.min || c.scales.x.max !== w.max) c.setScale('x', w);
    for (const b of spanButtons) b.classList.toggle('active', !view.custom && String(view.span) === b.dataset.span);
    scroll.min = String(r.first);
    scroll.max = String(r.last);
    scroll.value = String(view.end ?? r.last);
    scroll.disabled = view.span == null && !view.custom;
    latest.classList.toggle('active', view.end == null && !view.custom);
    shownRange.textContent = `${w.min.toFixed(1)}–${w.max.toFixed(1)} s`;
  }

  // The "now" line, and the x range shared by every chart.
  const nowLine = (u) => {
    if (now == null) return;
    const x = Math.round(u.valToPos(now, 'x', true));
    const ctx = u.ctx;
    ctx.save();
    ctx.strokeStyle = '#111';
    ctx.lineWidth = 1.5 * devicePixelRatio;
    ctx.beginPath();
    ctx.moveTo(x, u.bbox.top);
    ctx.lineTo(x, u.bbox.top + u.bbox.height);
    ctx.stroke();
    ctx.restore();
  };
  const shareScale = (u, key) => {
    if (key !== 'x' || syncing) return;
    syncing = true;
    const { min, max } = u.scales.x;
    for (const c of charts) if (c !== u && (c.scales.x.min !== min || c.scales.x.max !== max)) c.setScale('x', { min, max });
    shownRange.textContent = `${min.toFixed(1)}–${max.toFixed(1)} s`;
    syncing = false;
  };
  const wheel = (u) => {
    u.over.addEventListener('wheel', (e) => {
      e.preventDefault();
      const { min, max } = u.scales.x;
      const spanNow = max - min;
      if (!(spanNow > 0)) return;
      let range;
      if (e.shiftKey) {
        const d = spanNow * 0.1 * Math.sign(e.deltaY || e.deltaX);
        range = { min: min + d, max: max + d };
      } else {
        const at = u.posToVal(e.offsetX, 'x');
        const k = e.deltaY < 0 ? 0.8 : 1.25;
        range = { min: at - (at - min) * k, max: at + (max - at) * k };
      }
      view.custom = range;
      u.setScale('x', range);
    }, { passive: false });
    u.over.addEventListener('dblclick', () => { view.custom = null; apply(); });
    u.over.addEventListener('mouseup', () => {
      if (u.select.width > 0) setTimeout(() => { view.custom = { min: u.scales.x.min, max: u.scales.x.max }; apply(); }, 0);
    });
  };

  // The timeline: one lane per run, behaviours as bands, events (▼) and switches (|).
  const lane = (u, r) => {
    const h = u.bbox.height / runs;
    const top = u.bbox.top + r * h;
    return { top, h, bandTop: top + h * 0.28, bandH: h * 0.6 };
  };
  const drawTimeline = (u) => {
    const ctx = u.ctx, dpr = devicePixelRatio;
    const px = (t) => u.valToPos(t, 'x', true);
    const left = u.bbox.left, right = u.bbox.left + u.bbox.width;
    ctx.save();
    ctx.font = `${Math.round(12 * dpr)}px system-ui, sans-serif`;
    ctx.textBaseline = 'middle';
    ctx.textAlign = 'center';
    drawnLabels = [];
    for (let r = 0; r < runs; ++r) {
      const { top, h, bandTop, bandH } = lane(u, r);
      const { frames, notes } = data[r];
      const bands = behaviourBands(frames);
      ctx.save();
      ctx.beginPath();
      ctx.rect(left, top, u.bbox.width, h);
      ctx.clip();
      for (const b of bands) {
        const x0 = Math.max(left - 2, px(b.from)), x1 = Math.min(right + 2, px(b.to));
        if (x1 < left || x0 > right) continue;
        ctx.fillStyle = colourOf(b.behaviour, r);
        ctx.fillRect(x0, bandTop, Math.max(1, x1 - x0), bandH);
      }
      // Each label inside its own band's visible part, never over another band.
      for (const l of bandLabels(bands, px, left, right, (t) => ctx.measureText(t).width, (b) => texts[r].get(b.behaviour) ?? [b.behaviour], 4 * dpr)) {
        ctx.save();
        ctx.beginPath();
        ctx.rect(l.x0, bandTop, l.x1 - l.x0, bandH);
        ctx.clip();
        ctx.fillStyle = textOn(colourOf(l.band.behaviour, r));
        ctx.fillText(l.text, l.x, bandTop + bandH / 2);
        ctx.restore();
        const w = ctx.measureText(l.text).width;
        drawnLabels.push({ lane: r, text: l.text, behaviour: l.band.behaviour, from: l.band.from, to: l.band.to,
          left: (l.x - w / 2) / dpr, right: (l.x + w / 2) / dpr, x0: l.x0 / dpr, x1: l.x1 / dpr });
      }
      ctx.fillStyle = '#222';
      for (const s of notes.switches) ctx.fillRect(px(s.t) - dpr, bandTop - 2 * dpr, 2 * dpr, bandH + 4 * dpr);
      ctx.fillStyle = '#c03020';
      for (const e of notes.events) {
        const x = px(e.t);
        ctx.beginPath();
        ctx.moveTo(x - 5 * dpr, top + 2 * dpr);
        ctx.lineTo(x + 5 * dpr, top + 2 * dpr);
        ctx.lineTo(x, bandTop - 2 * dpr);
        ctx.fill();
      }
      ctx.restore();
      if (runs > 1) {
        // The lane's run, in its colour, left of the lane.
        ctx.fillStyle = RUN_COLOURS[r];
        ctx.font = `bold ${Math.round(13 * dpr)}px system-ui, sans-serif`;
        ctx.textAlign = 'right';
        ctx.fillText(RUN_NAMES[r], left - 8 * dpr, bandTop + bandH / 2);
        ctx.font = `${Math.round(12 * dpr)}px system-ui, sans-serif`;
        ctx.textAlign = 'center';
        if (r > 0) {
          ctx.fillStyle = '#ccc';
          ctx.fillRect(left, top, u.bbox.width, dpr);
        }
      }
    }
    ctx.restore();
    nowLine(u);
  };
  let drawnLabels = [];  // the band labels last drawn (tests), CSS px of the canvas
  const tlHeight = () => (runs > 1 ? 84 + 56 * runs : 112);
  const timeline = new uPlot({
    title: runs > 1 ? 'Behaviours of each run: click a lane for the planner\'s reason for a switch' : 'Behaviours: click for the planner\'s reason for a switch',
    width: Math.max(300, container.clientWidth - 4), height: tlHeight(),
    cursor: { sync: { key: syncKey }, drag: { x: true, y: false }, y: false, points: { show: false } },
    scales: { x: { time: false }, y: { range: [0, 1] } },
    legend: { show: false },
    // An empty y axis as wide as the others', so that every chart's times line up.
    axes: [{ label: 'time (s)', labelSize: 16, size: AXIS_X }, { label: '', labelSize: 16, size: 52, values: () => [], grid: { show: false }, ticks: { show: false } }],
    series: [{ label: 't (s)' }, { label: 'band', show: false }],
    hooks: { draw: [drawTimeline], setScale: [shareScale], ready: [wheel] },
  }, [[], []], tlEl);
  timeline.family = { id: 'timeline', title: 'Behaviours' };
  charts.push(timeline);
  if (onPickTime) {
    timeline.over.addEventListener('click', (e) => {
      if (timeline.select.width > 0) return;
      const r = Math.min(runs - 1, Math.max(0, Math.floor(e.offsetY / (timeline.over.clientHeight / runs))));
      onPickTime(timeline.posToVal(e.offsetX, 'x'), r);
    });
  }

  // The charts: one per family, its series once per run.
  for (const family of FAMILIES) {
    const el = node('div', 'chart');
    el.dataset.family = family.id;
    grid.append(el);
    const series = [];
    for (let r = 0; r < runs; ++r) {
      family.series.forEach((s, k) => series.push({
        label: runs > 1 ? `${RUN_NAMES[r]}: ${s.label} (${s.unit})` : `${s.label} (${s.unit})`,
        stroke: runs > 1 ? RUN_COLOURS[r] : s.colour,
        dash: runs > 1 && k > 0 ? [6, 4] : undefined,
        width: runs > 1 && r === 0 ? 2.4 : 1.5, spanGaps: false, value: fmt(3),
      }));
    }
    const u = new uPlot({
      title: family.title,
      width: 300, height,
      cursor: { sync: { key: syncKey }, drag: { x: true, y: false } },
      scales: { x: { time: false } },
      legend: { live: true },
      axes: [
        { label: 'time (s)', labelSize: 16, size: AXIS_X },
        { label: family.unit, labelSize: 16, size: 52 },
      ],
      series: [{ label: 't (s)', value: fmt(4) }, ...series],
      hooks: { draw: [nowLine], setScale: [shareScale], ready: [wheel] },
    }, [[], ...series.map(() => [])], el);
    u.family = family;
    u.box = el;
    charts.push(u);
  }

  // Sizes: the timeline as wide as the container, each chart as its grid cell.
  function layout() {
    const w = Math.max(300, container.clientWidth - 4);
    if (timeline.width !== w) timeline.setSize({ width: w, height: tlHeight() });
    for (const c of charts) {
      if (c === timeline || c.box.hidden) continue;
      const cw = Math.max(240, c.box.clientWidth - 2);
      if (c.width !== cw || c.height !== height) c.setSize({ width: cw, height });
    }
  }
  // Dragging the bar under the grid: taller or shorter plots.
  gutter.addEventListener('pointerdown', (e) => {
    const y0 = e.clientY, h0 = height;
    gutter.setPointerCapture(e.pointerId);
    const move = (m) => { height = Math.min(600, Math.max(200, h0 + (m.clientY - y0))); layout(); };
    const up = () => { gutter.removeEventListener('pointermove', move); gutter.removeEventListener('pointerup', up); };
    gutter.addEventListener('pointermove', move);
    gutter.addEventListener('pointerup', up);
  });

  function setRuns(list) {
    data = list.map((d) => ({ frames: d.frames ?? [], notes: d.notes ?? { switches: [], events: [] } }));
    while (data.length < runs) data.push({ frames: [], notes: { switches: [], events: [] } });
    let changed = false;
    for (const c of charts) {
      if (c === timeline) {
        const ts = uPlot.join(data.map((d) => [d.frames.map((f) => f.t), d.frames.map(() => 0.5)]));
        c.setData([ts[0], ts[0].map(() => 0.5)], false);
        continue;
      }
      const tables = data.map((d) => familyColumns(c.family, d.frames));
      const cols = runs > 1 ? uPlot.join(tables) : tables[0];
      c.setData(cols, false);
      // A family with nothing to show (no person in the scene) is hidden.
      const hide = cols.slice(1).every((col) => col.every((v) => v == null));
      if (c.box.hidden !== hide) { c.box.hidden = hide; changed = true; }
    }
    if (changed) layout();
    if (!view.custom) apply();
    for (const c of charts) c.redraw(false);
  }

  return {
    // The frames to draw (whole), and the notes (switches, events) to mark: one run's.
    setData(frames, notes) { setRuns([{ frames, notes }]); },
    // Several runs' at once, overlaid: [{frames, notes}, ...].
    setRuns,
    // The replay's time: a line on every chart, and the legends' values there.
    setNow(t) {
      now = t;
      for (const c of charts) {
        c.redraw(false);
        const i = indexAt(c.data[0], t);
        if (c !== timeline && i >= 0) c.setLegend({ idx: i });
      }
    },
    // The window: {span (s, or null: the whole run), end (s, or null: the latest)}.
    setWindow({ span: s = view.span, end = null } = {}) { view.span = s; view.end = end; view.custom = null; apply(); },
    resize: layout,
    root: container,
    // For tests: where time t lies on the timeline (in lane r), in the page's coordinates.
    timelinePoint(t, r = 0) {
      const box = timeline.over.getBoundingClientRect();
      const h = box.height / runs;
      return { x: box.left + timeline.valToPos(t, 'x'), y: box.top + h * r + h * 0.58 };
    },
    // For tests: the band labels drawn, and the timeline's plotting box (CSS px).
    bandLabels() {
      return { labels: drawnLabels, box: { left: timeline.bbox.left / devicePixelRatio, width: timeline.bbox.width / devicePixelRatio } };
    },
    // For tests: what each chart shows.
    describe() {
      return charts.map((c) => ({
        id: c.family.id,
        title: c.family.title,
        axes: c.axes.map((a) => a.label ?? null),
        series: c.series.slice(1).map((s) => s.label),
        colours: c.series.slice(1).map((s, i) => (typeof s.stroke === 'function' ? s.stroke(c, i + 1) : s.stroke)),
        points: c.data[0].length,
        first: c.data[0].length ? c.data[0][0] : null,
        last: c.data[0].length ? c.data[0][c.data[0].length - 1] : null,
        x: { min: c.scales.x.min, max: c.scales.x.max },
        hidden: c === timeline ? false : c.box.hidden,
        plot: (() => { const b = c.over.getBoundingClientRect(); return { x: b.x, y: b.y, w: b.width, h: b.height }; })(),
        legend: [...c.root.querySelectorAll('.u-legend .u-value')].map((v) => v.textContent),
      }));
    },
  };
}

// The plots (uPlot): one chart per quantity family with its unit, time in seconds
// on every x axis, the values under the cursor in each legend, drag to zoom (x),
// the wheel to zoom, shift+wheel to pan, double-click to reset; the behaviour
// timeline as labelled bands with the events and switches as markers on the same
// time axis. Every chart shares the cursor and the x range. A "now" line marks the
// replay's time. Clicking the timeline picks the time (an explanation of the
// switch nearest to it).
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { FAMILIES, familyColumns, behaviourBands, frameIndexAt } from './model.js';

const fmt = (digits) => (u, v) => (v == null ? '—' : Number(v).toPrecision(digits));

export function createPlots(container, { colourOf, onPickTime = null, syncKey = 'rtlplan', follow = 0 } = {}) {
  const charts = [];
  let now = null;         // the replay's time, s
  let frames = [];
  let notes = { switches: [], events: [] };
  let zoomed = false;     // the user chose a range: a live view stops following
  let syncing = false;
  const width = () => Math.max(300, container.clientWidth - 4);

  // The "now" line, and the x range shared by every chart.
  const nowLine = (u) => {
    if (now == null) return;
    const x = Math.round(u.valToPos(now, 'x', true));
    const ctx = u.ctx;
    ctx.save();
    ctx.strokeStyle = '#111';
    ctx.lineWidth = 1.5;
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
    syncing = false;
  };
  const wheel = (u) => {
    u.over.addEventListener('wheel', (e) => {
      e.preventDefault();
      const { min, max } = u.scales.x;
      const span = max - min;
      if (!(span > 0)) return;
      zoomed = true;
      if (e.shiftKey) {
        const d = span * 0.1 * Math.sign(e.deltaY || e.deltaX);
        u.setScale('x', { min: min + d, max: max + d });
      } else {
        const at = u.posToVal(e.offsetX, 'x');
        const k = e.deltaY < 0 ? 0.8 : 1.25;
        u.setScale('x', { min: at - (at - min) * k, max: at + (max - at) * k });
      }
    }, { passive: false });
    u.over.addEventListener('dblclick', () => { zoomed = false; fit(); });
    u.over.addEventListener('mouseup', () => { if (u.select.width > 0) zoomed = true; });
  };

  for (const family of FAMILIES) {
    const el = document.createElement('div');
    el.className = 'chart';
    el.dataset.family = family.id;
    container.append(el);
    const u = new uPlot({
      title: family.title,
      width: width(), height: 140,
      cursor: { sync: { key: syncKey }, drag: { x: true, y: false } },
      scales: { x: { time: false } },
      legend: { live: true },
      axes: [
        { label: 'time (s)', labelSize: 16, size: 34 },
        { label: family.unit, labelSize: 16, size: 52 },
      ],
      series: [
        { label: 't (s)', value: fmt(4) },
        ...family.series.map((s) => ({ label: `${s.label} (${s.unit})`, stroke: s.colour, width: 1.5, spanGaps: false, value: fmt(3) })),
      ],
      hooks: { draw: [nowLine], setScale: [shareScale], ready: [wheel] },
    }, familyColumns(family, []), el);
    u.family = family;
    charts.push(u);
  }

  // The timeline: behaviours as bands, events (▼) and switches (|) as markers.
  const drawTimeline = (u) => {
    const ctx = u.ctx, top = u.bbox.top, h = u.bbox.height;
    const px = (t) => u.valToPos(t, 'x', true);
    ctx.save();
    ctx.beginPath();
    ctx.rect(u.bbox.left, top, u.bbox.width, h);
    ctx.clip();
    ctx.font = `${Math.round(11 * devicePixelRatio)}px sans-serif`;
    ctx.textBaseline = 'middle';
    for (const b of behaviourBands(frames)) {
      const x0 = px(b.from), x1 = px(b.to);
      ctx.fillStyle = colourOf(b.behaviour);
      ctx.fillRect(x0, top + h * 0.35, Math.max(1, x1 - x0), h * 0.4);
      const w = ctx.measureText(b.behaviour).width;
      if (x1 - x0 > w + 6) {
        ctx.fillStyle = '#fff';
        ctx.fillText(b.behaviour, x0 + 3, top + h * 0.55);
      }
    }
    ctx.fillStyle = '#333';
    for (const s of notes.switches) ctx.fillRect(px(s.t) - 1, top + h * 0.3, 2, h * 0.5);
    ctx.fillStyle = '#c03020';
    for (const e of notes.events) {
      const x = px(e.t);
      ctx.beginPath();
      ctx.moveTo(x - 5 * devicePixelRatio, top + 2);
      ctx.lineTo(x + 5 * devicePixelRatio, top + 2);
      ctx.lineTo(x, top + h * 0.3);
      ctx.fill();
    }
    ctx.restore();
    nowLine(u);
  };
  const tlEl = document.createElement('div');
  tlEl.className = 'chart timeline';
  container.append(tlEl);
  const timeline = new uPlot({
    title: 'Behaviours (bands), events (▼) and switches (|): click for the planner\'s reason',
    width: width(), height: 110,
    cursor: { sync: { key: syncKey }, drag: { x: true, y: false }, y: false, points: { show: false } },
    scales: { x: { time: false }, y: { range: [0, 1] } },
    legend: { show: false },
    // An empty y axis as wide as the others', so that every chart's times line up.
    axes: [{ label: 'time (s)', labelSize: 16, size: 34 }, { label: '', labelSize: 16, size: 52, values: () => [], grid: { show: false }, ticks: { show: false } }],
    series: [{ label: 't (s)' }, { label: 'band', show: false }],
    hooks: { draw: [drawTimeline], setScale: [shareScale], ready: [wheel] },
  }, [[], []], tlEl);
  timeline.family = { id: 'timeline', title: 'Behaviours' };
  charts.push(timeline);
  if (onPickTime) {
    timeline.over.addEventListener('click', (e) => {
      if (timeline.select.width > 0) return;
      onPickTime(timeline.posToVal(e.offsetX, 'x'));
    });
  }

  function range() {
    if (frames.length === 0) return null;
    const t1 = frames[frames.length - 1].t;
    const t0 = follow > 0 ? Math.max(frames[0].t, t1 - follow) : frames[0].t;
    return { min: t0, max: Math.max(t1, t0 + 1) };
  }
  function fit() {
    const r = range();
    if (r) for (const c of charts) c.setScale('x', r);
  }

  return {
    // The frames to draw (whole), and the notes (switches, events) to mark.
    setData(newFrames, newNotes) {
      frames = newFrames;
      notes = newNotes;
      for (const c of charts) {
        if (c === timeline) { c.setData([frames.map((f) => f.t), frames.map(() => 0.5)], false); continue; }
        const cols = familyColumns(c.family, frames);
        c.setData(cols, false);
        // A family with nothing to show (no person in the scene) is hidden.
        c.root.parentElement.hidden = cols.slice(1).every((col) => col.every((v) => v == null));
      }
      if (!zoomed) fit();
      else for (const c of charts) c.redraw(false);
    },
    // The replay's time: a line on every chart, and the legends' values there.
    setNow(t) {
      now = t;
      const i = frameIndexAt(frames, t);
      for (const c of charts) {
        c.redraw(false);
        if (c !== timeline && i >= 0) c.setLegend({ idx: i });
      }
    },
    resize() { for (const c of charts) c.setSize({ width: width(), height: c === timeline ? 110 : 140 }); },
    // For tests: where time t lies on the timeline, in the page's coordinates.
    timelinePoint(t) {
      const r = timeline.over.getBoundingClientRect();
      return { x: r.left + timeline.valToPos(t, 'x'), y: r.top + r.height * 0.55 };
    },
    // For tests: what each chart shows.
    describe() {
      return charts.map((c) => ({
        id: c.family.id,
        title: c.family.title,
        axes: c.axes.map((a) => a.label ?? null),
        series: c.series.slice(1).map((s) => s.label),
        points: c.data[0].length,
        last: c.data[0].length ? c.data[0][c.data[0].length - 1] : null,
        x: { min: c.scales.x.min, max: c.scales.x.max },
        legend: [...c.root.querySelectorAll('.u-legend .u-value')].map((v) => v.textContent),
      }));
    },
  };
}

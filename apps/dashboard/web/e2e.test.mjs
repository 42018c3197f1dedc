// End to end in headless Chromium (Debian's chromium, driven by playwright-core).
//   node e2e.test.mjs RTLPLAN EXAMPLES CHROMIUM OUT_DIR HOSTILE_NAMES_SCENARIO
// Every page at 1600×1000.
// 1. Live, the whiteboard: the page loads under the server's Content-Security-Policy
//    without a violation; the 3-D view, the automaton and the timeline are in view
//    together and every plot is at least 150 px tall; the timeline's band labels lie
//    inside their own bands, with a colour legend; every observation's description
//    and what every behaviour does are on the page; the plots have time and unit axes
//    and grow; a click on the board drops a stain, and the robot reaches it, wipes it
//    and goes back to wiping; clicking that switch (in the log, and on the timeline)
//    shows the planner's reason and the STL reach's margin; a page of another origin
//    cannot drive the loop.
// 2. Live, the authors' 45-state whiteboard automaton, the page opened 12 s into the
//    run: its plots start at t = 0 (the server's history), the whole run and a window
//    scrolled back can be shown; the automaton laid out with no two states and no two
//    state labels overlapping, the committed state and the consistent state set marked
//    as the frame says, the restriction to σu hiding the others; it zooms (buttons,
//    wheel), pans, and takes the whole page showing all of itself and its key; the
//    plan's arrows are labelled with what their behaviours do.
// 3. Replay: a recorded run, the slider moved to a time: the time, the behaviour, the
//    3-D view's tool, the automaton's state and set and the plots' legends show that
//    time's frame, read here from the log itself; the 3-D view draws the tool's trail,
//    the reference's path, the board's barrier, the commanded force while wiping and
//    the ε-ball of a running reach. Compare: two logs, each run's panels showing its
//    own frame at the slider's time, both overlaid on shared axes (each run in its
//    fixed colour, the legend's values the logs'), a behaviour that does the same in
//    the same colour in both; then side by side.
// 4. A spec whose names look like markup: shown as text, no element made of them.
// Prints the page's size and its first paint; writes screenshots to OUT_DIR.
import { spawn, spawnSync } from 'node:child_process';
import { createServer } from 'node:http';
import { readFileSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { overlappingPairs } from './src/model.js';

const [rtlplan, examples, browserPath, outDir, hostileNames] = process.argv.slice(2);
mkdirSync(outDir, { recursive: true });
const fail = (why) => { console.error(`e2e: FAILED: ${why}`); process.exitCode = 1; };
const check = (ok, why) => { if (!ok) fail(why); return ok; };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const VIEWPORT = { width: 1600, height: 1000 };
const RUN_COLOURS = ['#1d4ed8', '#ea580c'];  // model.js: a comparison's fixed colours

// The page's layout at VIEWPORT: the 3-D view, the automaton and the timeline of run i
// wholly in view, every plot shown at least 150 px tall.
async function checkLayout(page, what, i = 0) {
  await page.evaluate(() => window.scrollTo(0, 0));
  const got = await page.evaluate((i) => {
    const run = window.rtlplan.runs[i];
    const box = (e) => { const b = e.getBoundingClientRect(); return { top: b.top, left: b.left, bottom: b.bottom, right: b.right, h: b.height, w: b.width }; };
    const root = run.root;
    const timeline = (window.rtlplan.overlay?.root.offsetParent ? window.rtlplan.overlay.root : run.charts).querySelector('.timeline .u-over');
    return {
      view: box(root.querySelector('.view')), automaton: box(root.querySelector('.automaton-panel')), timeline: box(timeline),
      plots: (window.rtlplan.overlay?.root.offsetParent ? window.rtlplan.overlay : run.plots).describe().filter((c) => c.id !== 'timeline' && !c.hidden).map((c) => ({ id: c.id, h: c.plot.h, w: c.plot.w })),
    };
  }, i);
  for (const part of ['view', 'automaton', 'timeline']) {
    const b = got[part];
    check(b.top >= 0 && b.left >= 0 && b.bottom <= VIEWPORT.height + 0.5 && b.right <= VIEWPORT.width + 0.5 && b.h > 40 && b.w > 200,
      `${what}: the ${part} is not wholly in view at ${VIEWPORT.width}×${VIEWPORT.height} (${JSON.stringify(b)})`);
  }
  check(got.plots.length >= 4, `${what}: only ${got.plots.length} plots shown`);
  for (const p of got.plots) check(p.h >= 150 && p.w >= 250, `${what}: the ${p.id} plot is ${p.w.toFixed(0)}×${p.h.toFixed(0)} px (at least 250×150 wanted)`);
  console.log(`e2e: ${what}: at ${VIEWPORT.width}×${VIEWPORT.height} the 3-D view (${got.view.w.toFixed(0)}×${got.view.h.toFixed(0)}), the automaton (${got.automaton.w.toFixed(0)}×${got.automaton.h.toFixed(0)}) and the timeline (bottom at ${got.timeline.bottom.toFixed(0)} px) are in view; plots ${got.plots.map((p) => `${p.w.toFixed(0)}×${p.h.toFixed(0)}`).join(', ')} px`);
}
// The timeline's band labels: each inside its own band's visible part and the plot.
async function checkBandLabels(page, plots, what) {
  const { labels, box } = await page.evaluate((p) => (p === 'overlay' ? window.rtlplan.overlay : window.rtlplan.runs[p].plots).bandLabels(), plots);
  check(labels.length > 0, `${what}: no band is labelled`);
  for (const l of labels) {
    check(l.left >= l.x0 - 0.5 && l.right <= l.x1 + 0.5 && l.x0 >= box.left - 0.5 && l.x1 <= box.left + box.width + 0.5,
      `${what}: the label '${l.text}' (${l.left.toFixed(0)}–${l.right.toFixed(0)} px) leaves its band (${l.x0.toFixed(0)}–${l.x1.toFixed(0)} px) or the plot`);
  }
  return labels;
}

// A server for `args`, on a free port it reports.
async function serve(args) {
  const child = spawn(rtlplan, ['serve', ...args, '--port', '0', '--speed', '2'], { stdio: ['ignore', 'pipe', 'inherit'] });
  const at = await new Promise((resolve, reject) => {
    let out = '';
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/[0-9.]+:\d+\//);
      if (m) resolve(m[0]);
    });
    child.on('exit', (code) => reject(new Error(`rtlplan serve exited with ${code}`)));
    setTimeout(() => reject(new Error('rtlplan serve did not start')), 20000);
  });
  return { child, at };
}
// Stops a server with SIGTERM, as Ctrl-C would.
async function stop(child) {
  const stopped = new Promise((r) => child.on('exit', () => r(true)));
  child.kill('SIGTERM');
  if (!await Promise.race([stopped, sleep(5000).then(() => false)])) {
    fail('rtlplan serve did not stop on SIGTERM');
    child.kill('SIGKILL');
  }
}
async function open(browser, url) {
  const page = await browser.newPage({ viewport: VIEWPORT });
  page.on('pageerror', (e) => fail(`page error: ${e.message}`));
  page.on('console', (m) => { if (/Content.Security.Policy/i.test(m.text())) fail(`CSP violation: ${m.text()}`); });
  const served = await page.goto(url);
  return { page, served };
}
// The frame of a recording at time t, as a reader of the file finds it: the last
// frame at or before t, with the fields written only on change carried forward.
function recordedFrame(path, t) {
  const lines = readFileSync(path, 'utf8').split('\n').filter((l) => l.trim());
  let at = null;
  const carried = {};
  for (const line of lines.slice(1)) {
    const f = JSON.parse(line);
    if (f.end || f.t > t) break;
    for (const k of ['visuals', 'set', 'enabled']) if (k in f) carried[k] = f[k];
    at = { ...f, ...carried };
  }
  return at;
}

const browser = await chromium.launch({
  executablePath: browserPath,
  args: ['--no-sandbox', '--disable-dev-shm-usage', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--disable-background-networking', '--disable-component-update', '--no-first-run'],
});
const servers = [];
try {
  // --- 1. Live: the whiteboard ---------------------------------------------------
  const live = await serve([join(examples, 'whiteboard.yaml')]);
  servers.push(live.child);
  console.log(`e2e: serving at ${live.at}`);
  const { page, served } = await open(browser, live.at);
  const csp = served.headers()['content-security-policy'] || '';
  check(csp.includes("script-src 'self'") && served.headers()['x-frame-options'] === 'DENY', `the page lacks its security headers (CSP: ${csp})`);
  await page.waitForFunction(() => document.getElementById('connection').textContent === 'connected', null, { timeout: 120000 });
  await page.waitForFunction(() => window.rtlplan.frames > 5, null, { timeout: 60000 });
  // The page's size and first paint, on this loaded page.
  const load = await page.evaluate(() => {
    const nav = performance.getEntriesByType('navigation')[0];
    const files = performance.getEntriesByType('resource').filter((r) => !r.name.includes('/api/'));
    const paint = performance.getEntriesByName('first-contentful-paint')[0];
    const ready = performance.getEntriesByName('rtlplan-ready')[0];
    return {
      bytes: files.reduce((s, r) => s + r.decodedBodySize, nav.decodedBodySize),
      transferred: files.reduce((s, r) => s + r.transferSize, nav.transferSize),
      paint: paint ? paint.startTime : null,
      ready: ready ? ready.startTime : null,
    };
  });
  console.log(`e2e: page size ${(load.bytes / 1024).toFixed(0)} KiB (${(load.transferred / 1024).toFixed(0)} KiB transferred, gzip); first contentful paint ${load.paint?.toFixed(0)} ms, first frame drawn ${load.ready?.toFixed(0)} ms after navigation`);
  check(load.paint != null, 'no first contentful paint was recorded');
  // The layout: the story on one screen.
  await checkLayout(page, 'live');
  // The key: what each behaviour does, each observation's description, on the page.
  const key = await page.evaluate(async () => ({
    info: await (await fetch('api/info')).json(),
    descriptions: [...document.querySelectorAll('.obs .obs-what')].map((e) => e.textContent),
    behaviours: [...document.querySelectorAll('.run-side .key-behaviours li')].map((e) => e.innerText.replace(/\s+/g, ' ')),
    legend: [...document.querySelectorAll('.run .timeline-legend .legend-item')].map((e) => e.textContent),
  }));
  check(JSON.stringify(key.descriptions) === JSON.stringify(key.info.observations.map((o) => o.description)), `the observations' descriptions are not shown: ${key.descriptions}`);
  check(key.behaviours.some((b) => b.includes('wleft') && b.includes('wipe_left')) && key.behaviours.some((b) => b.includes('sp') && b.includes('reach stain')), `the key does not say what each behaviour does: ${key.behaviours}`);
  check(key.info.behaviours.every((b) => key.legend.some((l) => l.startsWith(b.name))) && key.legend.includes('▼ event'), `the timeline has no colour legend of every behaviour: ${key.legend}`);
  console.log(`e2e: the key: ${key.behaviours.join('; ')}; observations: ${key.descriptions.join('; ')}`);
  // The plots: every chart with a time axis and a unit, and growing.
  const plots0 = await page.evaluate(() => window.rtlplan.runs[0].plots.describe());
  await sleep(1500);
  const plots1 = await page.evaluate(() => window.rtlplan.runs[0].plots.describe());
  for (const [i, p] of plots1.entries()) {
    check(p.axes[0] === 'time (s)', `${p.id}: the x axis is not labelled in seconds (${p.axes[0]})`);
    if (p.id === 'timeline') continue;
    check(typeof p.axes[1] === 'string' && p.axes[1].length > 0, `${p.id}: the y axis has no unit`);
    check(p.series.every((s) => /\(.+\)$/.test(s)), `${p.id}: a legend entry has no unit (${p.series})`);
    check(p.last > plots0[i].last, `${p.id}: the plot did not update (${plots0[i].last} then ${p.last})`);
  }
  console.log(`e2e: ${plots1.length} charts with time and unit axes, updating (${plots1.map((p) => `${p.id}: ${p.points} points`).join(', ')})`);
  const bandTexts = await checkBandLabels(page, 0, 'the live timeline');
  check(bandTexts.some((l) => l.text === 'wleft · wipe_left'), `the band of wleft does not say its motion: ${bandTexts.map((l) => l.text)}`);
  // Wait for the robot to wipe (the scenario starts on the left half), then click the board.
  await page.waitForFunction(() => ['wleft', 'wright'].includes(document.querySelector('.run .behaviour').textContent), null, { timeout: 120000 });
  const at = await page.evaluate(() => window.rtlplan.runs[0].view.project(0.45, 0.3, 0.02));
  await page.mouse.click(at.x, at.y);
  console.log(`e2e: clicked the board at (${Math.round(at.x)}, ${Math.round(at.y)})`);
  // The stain is where the click was (the scenario's own comes later, 5 cm away).
  await page.waitForFunction(() => (window.rtlplan.runs[0].frame().visuals ?? []).some((v) => v.role === 'stain' && Math.hypot(v.p[0] - 0.45, v.p[1] - 0.3) < 0.01), null, { timeout: 20000 });
  console.log('e2e: a stain lies where the board was clicked');
  await page.waitForFunction(() => window.rtlplan.behaviours.includes('sp'), null, { timeout: 90000 });
  console.log('e2e: reaching the stain (sp)');
  await page.waitForFunction(() => window.rtlplan.behaviours.includes('wstain'), null, { timeout: 90000 });
  console.log('e2e: wiping the stain (wstain)');
  await page.waitForFunction(() => {
    const b = window.rtlplan.behaviours;
    const i = b.lastIndexOf('wstain');
    return i >= 0 && b.slice(i + 1).some((x) => x === 'wleft' || x === 'wright');
  }, null, { timeout: 120000 });
  console.log('e2e: back to the nominal wiping');
  // The switch to the reach, explained: from the log, and from the timeline. The loop is
  // paused first (and the page waits until it says so, and until the run's time stands
  // still), so that neither the log nor the timeline's window moves while they are read,
  // however fast or slow the machine is.
  await page.click('#pause');
  await page.waitForFunction(() => document.getElementById('pause').textContent === 'resume', null, { timeout: 60000 });
  await page.waitForFunction(() => {
    const t = window.rtlplan.runs[0].frame().t;
    const still = window.rtlplan.lastT === t;
    window.rtlplan.lastT = t;
    return still && window.rtlplan.runs[0].frame().paused === true;
  }, null, { timeout: 60000, polling: 250 });
  await page.locator('.run .log li.switch', { hasText: '→ sp' }).first().click();
  const fromLog = await page.evaluate(() => window.rtlplan.runs[0].explain.textContent);
  check(/reason: .*behaviour sp takes edge/.test(fromLog), `no planner's reason for the switch to sp: ${fromLog}`);
  check(/state set: \{[0-9, ]+\}/.test(fromLog) && /matched cube: .*sp/.test(fromLog) && /observations true: .*stain/.test(fromLog), `the explanation lacks the state set, cube or σu: ${fromLog}`);
  check(/STL reach: stain, .*met at [0-9.]+ s, margin [0-9.]+ s/.test(fromLog), `no STL margin in the explanation: ${fromLog}`);
  const spAt = Number(fromLog.match(/t = ([0-9.]+) s: \S+ → sp/)[1]);
  // The latest switch, clicked on the timeline (which shows the last 30 s).
  const latest = await page.evaluate(() => document.querySelector('.run .log li.switch').textContent);
  const [, latestAt, latestMove] = latest.match(/^t=([0-9.]+) s: (.*)$/);
  const shownRange = (await page.evaluate(() => window.rtlplan.runs[0].plots.describe())).find((c) => c.id === 'timeline').x;
  check(Number(latestAt) >= shownRange.min && Number(latestAt) <= shownRange.max, `the latest switch (${latestAt} s) is not on the timeline (${shownRange.min}–${shownRange.max} s)`);
  const point = await page.evaluate((t) => window.rtlplan.runs[0].plots.timelinePoint(t), Number(latestAt));
  await page.evaluate(() => { window.rtlplan.runs[0].explain.textContent = ''; });
  await page.mouse.click(point.x, point.y);
  // The explanation may come after the click's handler has asked for it: wait for it.
  await page.waitForFunction(() => window.rtlplan.runs[0].explain.textContent !== '', null, { timeout: 20000 }).catch(() => {});
  const fromTimeline = await page.evaluate(() => window.rtlplan.runs[0].explain.textContent);
  check(fromTimeline.includes(`t = ${latestAt} s: ${latestMove}`) && /reason: /.test(fromTimeline), `a click on the timeline at ${latestAt} s did not explain that switch (${latestMove}): ${fromTimeline}`);
  console.log(`e2e: the switch to sp at ${spAt} s explained from the log, the one at ${latestAt} s (${latestMove}) from the timeline: ${fromLog.slice(0, 160)}`);
  await page.click('#pause');
  await page.waitForFunction(() => document.getElementById('pause').textContent === 'pause', null, { timeout: 60000 });
  // Another site's page posts commands: the server refuses them, the loop runs on.
  const site = createServer((req, res) => { res.writeHead(200, { 'Content-Type': 'text/html' }); res.end('<!doctype html><title>another site</title>'); });
  await new Promise((r) => site.listen(0, '127.0.0.1', r));
  const other = await browser.newPage();
  await other.goto(`http://127.0.0.1:${site.address().port}/`);
  const tried = await other.evaluate(async (target) => {
    const pause = '{"type": "pause"}';
    const results = await Promise.allSettled([
      fetch(`${target}api/command`, { method: 'POST', mode: 'no-cors', headers: { 'Content-Type': 'text/plain' }, body: pause }),
      fetch(`${target}api/command`, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: pause }),
    ]);
    return results.map((r) => (r.status === 'fulfilled' ? `${r.value.type} response` : 'rejected')).join(', ');
  }, live.at);
  await other.close();
  site.close();
  await sleep(1000);
  check(await page.evaluate(() => document.getElementById('pause').textContent) === 'pause', 'a page of another origin paused the loop');
  console.log(`e2e: commands from another origin had no effect (what that page saw: ${tried})`);
  const colours = await page.evaluate(() => window.rtlplan.runs[0].view.colours());
  console.log(`e2e: the 3-D view shows ${colours} distinct colours`);
  check(colours >= 8, `the 3-D view looks blank (${colours} colours)`);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: join(outDir, 'live.png') });
  await page.close();
  await stop(live.child);

  // --- 2. Live: the authors' 45-state automaton ----------------------------------
  const authors = await serve([join(examples, 'whiteboard_authors.yaml')]);
  servers.push(authors.child);
  // The page comes 12 s into the run: the server's history brings what came before.
  for (let k = 0; k < 600; ++k) {
    const h = await (await fetch(`${authors.at}api/history`)).json();
    if (h.samples.length && h.samples[h.samples.length - 1].t >= 12) break;
    await sleep(200);
  }
  const { page: ap } = await open(browser, authors.at);
  await ap.waitForFunction(() => window.rtlplan.frames > 30 && window.rtlplan.history.frames[0]?.t === 0, null, { timeout: 120000 });
  const late = await ap.evaluate(() => ({ h: window.rtlplan.history.frames.map((f) => f.t), plots: window.rtlplan.runs[0].plots.describe() }));
  check(late.h[0] === 0 && late.h[late.h.length - 1] >= 12, `the late page's history runs ${late.h[0]}–${late.h[late.h.length - 1]} s, not from 0`);
  check(late.h.every((t, k) => k === 0 || t > late.h[k - 1]), 'the late page\'s history goes back in time');
  for (const p of late.plots) check(p.first === 0, `${p.id}: the late page's plot starts at ${p.first} s, not at the run's start`);
  // Scrollback: the whole run, then a 10 s window scrolled back to end at 11 s, then the latest again.
  await ap.click('.run .window-bar button[data-span="null"]');
  const whole = (await ap.evaluate(() => window.rtlplan.runs[0].plots.describe()))[1].x;
  check(whole.min === 0 && whole.max >= 12, `the whole run shown is ${whole.min}–${whole.max} s`);
  await ap.screenshot({ path: join(outDir, 'late-page-whole-run.png') });
  await ap.click('.run .window-bar button[data-span="10"]');
  await ap.evaluate(() => {
    const s = document.querySelector('.run .window-bar .scrollback');
    s.value = '11';
    s.dispatchEvent(new Event('input'));
  });
  const back = (await ap.evaluate(() => window.rtlplan.runs[0].plots.describe())).map((c) => c.x);
  check(back.every((x) => Math.abs(x.min - 1) < 0.02 && Math.abs(x.max - 11) < 0.02), `scrolled back to 1–11 s, the plots show ${JSON.stringify(back[1])}`);
  await ap.click('.run .window-bar .follow');
  await sleep(500);
  const again = await ap.evaluate(() => ({ x: window.rtlplan.runs[0].plots.describe()[1].x, t: window.rtlplan.runs[0].frame().t }));
  check(again.x.max > 11.5 && again.x.max - again.x.min <= 10.01, `back to the latest, the plots show ${JSON.stringify(again.x)} at t = ${again.t}`);
  console.log(`e2e: a page opened ${late.h[late.h.length - 1].toFixed(1)} s into the run has its history from t = 0 (${late.h.length} samples); the whole run, 1–11 s scrolled back and the latest 10 s shown`);
  await ap.click('.run .window-bar button[data-span="30"]');
  await checkLayout(ap, 'live, the authors\' automaton');
  const laid = await ap.evaluate(() => {
    const r = window.rtlplan.runs[0];
    return { layout: r.automaton.layout(), frame: r.frame() };
  });
  check(laid.layout.states === 45, `the authors' automaton has ${laid.layout.states} states, not 45`);
  check(overlappingPairs(laid.layout.boxes).length === 0, 'two states overlap in the layout');
  const labelPairs = overlappingPairs(laid.layout.labels);
  check(labelPairs.length === 0, `state labels overlap: ${JSON.stringify(labelPairs.slice(0, 5))}`);
  check(laid.layout.committed === laid.frame.state, `the committed state drawn is ${laid.layout.committed}, the frame's ${laid.frame.state}`);
  check(JSON.stringify(laid.layout.inSet) === JSON.stringify(laid.frame.set), `the state set drawn is ${laid.layout.inSet}, the frame's ${laid.frame.set}`);
  check(laid.layout.planEdges.length > 0, 'no edge of the plan is drawn');
  await ap.check('#restricted');
  const restricted = await ap.evaluate(() => ({ l: window.rtlplan.runs[0].automaton.layout(), f: window.rtlplan.runs[0].frame() }));
  const enabledPairs = new Set(restricted.f.enabled.map(([a, b]) => `${a}-${b}`)).size;
  check(restricted.l.hiddenEdges === restricted.l.edges - enabledPairs, `restricted to σu: ${restricted.l.hiddenEdges} arrows hidden, expected ${restricted.l.edges - enabledPairs}`);
  console.log(`e2e: the authors' automaton: ${laid.layout.states} states, ${laid.layout.edges} arrows, no overlap; state ${laid.frame.state} committed, set {${laid.frame.set}}; restricted to σu: ${restricted.l.edges - restricted.l.hiddenEdges} arrows shown`);
  await ap.uncheck('#restricted');
  // The plan's arrows say what their behaviours do.
  const planLabels = await ap.evaluate(() => [...document.querySelectorAll('.automaton .edge.on-plan .edge-label')].map((e) => e.textContent));
  check(planLabels.some((l) => /\b[a-e]:(wipe_|reach )/.test(l)), `the plan's arrows do not name their behaviours' motions: ${planLabels}`);
  await ap.locator('.automaton-panel').screenshot({ path: join(outDir, 'automaton.png') });
  // Zoom: the buttons, the wheel; pan by dragging.
  const scale = () => ap.evaluate(() => window.rtlplan.runs[0].automaton.scale());
  const z0 = await scale();
  await ap.click('.automaton-panel .zoom-in');
  const z1 = await scale();
  check(Math.abs(z1 / z0 - 1 / 0.7) < 0.02, `the zoom-in button scaled the automaton by ${z1 / z0}`);
  const svgBox = await ap.locator('.automaton-panel svg').boundingBox();
  await ap.mouse.move(svgBox.x + svgBox.width / 2, svgBox.y + svgBox.height / 2);
  await ap.mouse.wheel(0, -100);
  await ap.waitForFunction((z) => window.rtlplan.runs[0].automaton.scale() > z * 1.1, z1, { timeout: 10000 }).catch(() => {});
  const z2 = await scale();
  check(z2 > z1 * 1.1, `the wheel did not zoom in (${z1} then ${z2} px per unit)`);
  await ap.click('.automaton-panel .zoom-out');
  await ap.mouse.move(svgBox.x + svgBox.width / 2, svgBox.y + svgBox.height / 2);
  const v0 = await ap.evaluate(() => window.rtlplan.runs[0].automaton.viewBox());
  await ap.mouse.down();
  await ap.mouse.move(svgBox.x + svgBox.width / 2 - 120, svgBox.y + svgBox.height / 2 - 60, { steps: 5 });
  await ap.mouse.up();
  const v1 = await ap.evaluate(() => window.rtlplan.runs[0].automaton.viewBox());
  const zp = await scale();
  check(Math.abs((v1.x - v0.x) * zp - 120) < 3 && Math.abs((v1.y - v0.y) * zp - 60) < 3, `dragging by (-120, -60) px moved the view by (${((v1.x - v0.x) * zp).toFixed(1)}, ${((v1.y - v0.y) * zp).toFixed(1)}) px`);
  console.log(`e2e: the automaton zooms (${z0.toFixed(2)} → ${z1.toFixed(2)} px per unit by the button, ${z2.toFixed(2)} by the wheel) and pans`);
  // The whole page: all 45 states in view, and the key.
  await ap.click('.automaton-panel .enlarge');
  await ap.waitForFunction(() => document.querySelector('.automaton-panel').getBoundingClientRect().width >= 1599, null, { timeout: 10000 }).catch(() => {});
  const big = await ap.evaluate(() => {
    const a = window.rtlplan.runs[0].automaton;
    const v = a.viewBox();
    const panel = document.querySelector('.automaton-panel').getBoundingClientRect();
    const key = document.querySelector('.automaton-panel .automaton-key');
    return {
      panel: { w: panel.width, h: panel.height },
      outside: a.layout().boxes.filter((b) => b.x < v.x || b.y < v.y || b.x + b.w > v.x + v.w || b.y + b.h > v.y + v.h).length,
      key: key.offsetParent ? key.textContent : null,
    };
  });
  check(big.panel.w >= VIEWPORT.width - 1 && big.panel.h >= VIEWPORT.height - 1, `the automaton did not take the whole page (${big.panel.w}×${big.panel.h})`);
  check(big.outside === 0, `taking the whole page, ${big.outside} states are out of view`);
  check(big.key && big.key.includes('wipe_left') && big.key.includes('the user chose the left half'), `the whole page has no key to the propositions: ${big.key}`);
  await ap.screenshot({ path: join(outDir, 'automaton-whole-page.png') });
  await ap.keyboard.press('Escape');
  await ap.waitForFunction(() => document.querySelector('.automaton-panel').getBoundingClientRect().width < 1200, null, { timeout: 10000 }).catch(() => {});
  check(await ap.evaluate(() => document.querySelector('.automaton-panel').getBoundingClientRect().width < 1200), 'Escape did not bring the automaton back into its panel');
  console.log('e2e: the automaton takes the whole page with all 45 states and the key in view, and goes back on Escape');
  await ap.close();
  await stop(authors.child);

  // --- 3. Replay and compare -----------------------------------------------------
  const logA = join(outDir, 'whiteboard.jsonl'), logB = join(outDir, 'whiteboard_authors.jsonl');
  for (const [scenario, log] of [['whiteboard.yaml', logA], ['whiteboard_authors.yaml', logB]]) {
    const ran = spawnSync(rtlplan, ['run', join(examples, scenario), '--log', log, '--format', 'jsonl', '--report', join(outDir, `report-${scenario}`)], { encoding: 'utf8' });
    check(ran.status === 0, `rtlplan run ${scenario} exited with ${ran.status}: ${ran.stdout}${ran.stderr}`);
  }
  const seek = (p, t) => p.evaluate((t) => {
    const s = document.getElementById('slider');
    s.value = String(t);
    s.dispatchEvent(new Event('input'));
    return Number(s.value);  // the slider's own step (0.01 s) rounds t
  }, t);
  const shown = (p, i) => p.evaluate((i) => {
    const r = window.rtlplan.runs[i];
    const a = r.automaton.layout();
    return {
      time: r.root.querySelector('.time').textContent,
      behaviour: r.root.querySelector('.behaviour').textContent,
      tool: r.view.tool(),
      committed: a.committed, inSet: a.inSet,
      legend: r.plots.describe().find((c) => c.id === 'tracking').legend,
    };
  }, i);
  const agrees = (got, want, what) => {
    check(got.time === want.t.toFixed(2), `${what}: time shown ${got.time}, the log's frame ${want.t}`);
    check(got.behaviour === want.behaviour, `${what}: behaviour shown ${got.behaviour}, the log's ${want.behaviour}`);
    check(got.tool.every((v, k) => Math.abs(v - want.x[k]) < 1e-6), `${what}: the tool drawn at ${got.tool}, the log's ${want.x}`);
    check(got.committed === want.state, `${what}: state drawn ${got.committed}, the log's ${want.state}`);
    check(JSON.stringify(got.inSet) === JSON.stringify(want.set), `${what}: set drawn ${got.inSet}, the log's ${want.set}`);
    check(Number(got.legend[0]) === Number(want.t.toPrecision(4)), `${what}: the plots' legend is at ${got.legend[0]} s`);
    if (want.lyapunov > 0) check(Math.abs(Number(got.legend[1]) - Math.sqrt(want.lyapunov)) <= 5e-3 * Math.sqrt(want.lyapunov) + 1e-12, `${what}: the legend's √V ${got.legend[1]}, the log's ${Math.sqrt(want.lyapunov)}`);
    else check(got.legend[1] === '—', `${what}: the legend shows √V ${got.legend[1]} where no nominal motion runs`);
  };
  const replay = await serve(['--replay', logA]);
  servers.push(replay.child);
  const { page: rp } = await open(browser, replay.at);
  await rp.waitForFunction(() => window.rtlplan.replay, null, { timeout: 120000 });
  const times = [];
  for (const want of [3.217, 26.5, 41.0]) {
    const t = await seek(rp, want);
    times.push(t);
    agrees(await shown(rp, 0), recordedFrame(logA, t), `replay at ${t} s`);
  }
  console.log(`e2e: replay: at ${times.join(' s, ')} s the time, behaviour, tool, state, set and legends are the log's`);
  // The 3-D view: the trails, the barrier, the force while wiping; the ε-ball in a reach.
  const drawn = async (t) => { const at = await seek(rp, t); await sleep(100); return { at, d: await rp.evaluate(() => window.rtlplan.runs[0].view.describe()) }; };
  const wiping = await drawn(27.0);
  const wipingFrame = recordedFrame(logA, wiping.at);
  check(wiping.d.trail >= 100 && wiping.d.reference >= 100, `at ${wiping.at} s the trails have ${wiping.d.trail} and ${wiping.d.reference} points`);
  check(JSON.stringify(wiping.d.barriers) === '["board"]', `the barriers drawn are ${wiping.d.barriers}, not the board's`);
  check(Math.hypot(...wipingFrame.f_cmd) > 1 && wiping.d.force !== null, `wiping at ${wiping.at} s (the log's commanded force ${wipingFrame.f_cmd} N), no force arrow is drawn`);
  check(wiping.d.ball === null, `an ε-ball is drawn at ${wiping.at} s, where ${wipingFrame.behaviour} runs`);
  const reachAt = readFileSync(logA, 'utf8').split('\n').slice(1).filter((l) => l.trim()).map((l) => JSON.parse(l)).find((f) => f.behaviour === 'sp').t;
  const reaching = await drawn(reachAt + 0.1);
  check(recordedFrame(logA, reaching.at).behaviour === 'sp' && Math.abs(reaching.d.ball - 0.05) < 1e-9, `reaching the stain at ${reaching.at} s, the ε-ball drawn is ${reaching.d.ball}`);
  check(reaching.d.target.every((v, k) => Math.abs(v - recordedFrame(logA, reaching.at).target[k]) < 1e-6), 'x* is not drawn at the log\'s target');
  console.log(`e2e: the 3-D view at ${wiping.at} s: a trail of ${wiping.d.trail} points, the reference's of ${wiping.d.reference}, the board's barrier, the commanded force (${Math.hypot(...wipingFrame.f_cmd).toFixed(1)} N); at ${reaching.at} s the reach's ε-ball (${reaching.d.ball} m) around x*`);
  await seek(rp, 27.0);
  await rp.locator('.run .view').screenshot({ path: join(outDir, 'view3d.png') });
  await seek(rp, 26.5);
  await checkLayout(rp, 'replay');
  await rp.screenshot({ path: join(outDir, 'replay.png') });
  await rp.close();
  await stop(replay.child);
  const compare = await serve(['--replay', logA, '--compare', logB]);
  servers.push(compare.child);
  const { page: cp } = await open(browser, compare.at);
  await cp.waitForFunction(() => window.rtlplan.replay && window.rtlplan.runs.length === 2, null, { timeout: 120000 });
  for (const want of [12.0, 27.25]) {
    const t = await seek(cp, want);
    agrees(await shown(cp, 0), recordedFrame(logA, t), `compare, run A at ${t} s`);
    agrees(await shown(cp, 1), recordedFrame(logB, t), `compare, run B at ${t} s`);
  }
  const side = await cp.evaluate(() => [...document.querySelectorAll('.run')].map((r) => r.getBoundingClientRect().left));
  check(side.length === 2 && side[1] > side[0] + 300, `the two runs are not side by side (${side})`);
  console.log('e2e: compare: two recordings, each run\'s panels showing its own frame at 12 s and 27.25 s');
  // Overlaid on shared axes: both runs on every chart in their fixed colours, the
  // legend's values the logs' at the slider's time, one timeline lane each.
  const tc = await seek(cp, 27.25);
  const overlay = await cp.evaluate(() => window.rtlplan.overlay.describe());
  const tracking = overlay.find((c) => c.id === 'tracking');
  check(JSON.stringify(tracking.series) === JSON.stringify(['A: √V = |x − x*| (m)', 'B: √V = |x − x*| (m)']), `the overlaid tracking chart's series are ${tracking.series}`);
  check(JSON.stringify(tracking.colours) === JSON.stringify(RUN_COLOURS), `the runs' colours are ${tracking.colours}, not ${RUN_COLOURS}`);
  for (const c of overlay.filter((c) => c.id !== 'timeline' && c.series.length)) {
    check(c.series.every((s, k) => s.startsWith(k < c.series.length / 2 ? 'A: ' : 'B: ')), `${c.id}: the overlaid series are ${c.series}`);
    check(c.x.min === 0 && c.x.max === 60, `${c.id}: the overlay shows ${c.x.min}–${c.x.max} s, not both whole runs`);
  }
  const [fa, fb] = [recordedFrame(logA, tc), recordedFrame(logB, tc)];
  check(Number(tracking.legend[0]) === Number(tc.toPrecision(4)), `the overlay's legend is at ${tracking.legend[0]} s, the slider at ${tc} s`);
  for (const [k, f] of [[1, fa], [2, fb]]) {
    const v = tracking.legend[k];
    if (f.lyapunov > 0) check(Math.abs(Number(v) - Math.sqrt(f.lyapunov)) <= 5e-3 * Math.sqrt(f.lyapunov), `the overlay's ${k === 1 ? 'A' : 'B'} √V ${v}, the log's ${Math.sqrt(f.lyapunov)}`);
    else check(v === '—', `the overlay's ${k === 1 ? 'A' : 'B'} √V is ${v} where no nominal motion runs`);
  }
  const lanes = await checkBandLabels(cp, 'overlay', 'the overlaid timeline');
  check(lanes.some((l) => l.lane === 0) && lanes.some((l) => l.lane === 1), 'the overlaid timeline lacks a lane per run');
  const swatches = await cp.evaluate(() => [...document.querySelectorAll('#sides .run-side')].map((s) => Object.fromEntries([...s.querySelectorAll('.key-behaviours li')].map((li) => [li.querySelector('b').textContent, li.querySelector('.swatch').style.background]))));
  check(swatches[0].wleft === swatches[1].a && swatches[0].sp === swatches[1].c && swatches[0].wleft !== swatches[0].wright, `a behaviour that does the same is not one colour in both runs: ${JSON.stringify(swatches)}`);
  await checkLayout(cp, 'compare, overlaid');
  console.log(`e2e: compare overlaid on shared axes: ${overlay.length - 1} charts with both runs (A ${RUN_COLOURS[0]}, B ${RUN_COLOURS[1]}), √V at ${tc} s ${tracking.legend[1]} and ${tracking.legend[2]} m as in the logs; wleft (A) and a (B), both wipe_left, one colour`);
  await cp.screenshot({ path: join(outDir, 'compare-overlay.png') });
  await cp.uncheck('#overlay-mode');
  await sleep(300);
  await checkLayout(cp, 'compare, side by side', 1);
  check(await cp.evaluate(() => !document.getElementById('overlay').offsetParent), 'side by side, the overlay is still shown');
  await cp.screenshot({ path: join(outDir, 'compare.png') });
  await cp.close();
  await stop(compare.child);

  // --- 4. Markup-like names ------------------------------------------------------
  if (hostileNames) {
    const { child, at } = await serve([hostileNames]);
    servers.push(child);
    const { page: names } = await open(browser, at);
    await names.waitForFunction(() => window.rtlplan.frames > 2, null, { timeout: 120000 });
    await sleep(500);
    const seen = await names.evaluate(() => ({
      injected: document.querySelectorAll('#injected, img').length,
      shown: [...document.querySelectorAll('.automaton title, .behaviour')].some((t) => t.textContent.includes('<img id=injected src=x>')),
      controls: [...document.querySelectorAll('#world-controls button')].map((b) => b.textContent),
    }));
    check(seen.injected === 0, 'a name from the spec or the scene became markup in the page');
    check(seen.shown, 'the markup-like name is not shown as text');
    const option = '<img id=injected_choice src=x>: <img id=injected_option src=x>';
    check(seen.controls.includes(option), `the scene's markup-like choice is not a control (${seen.controls})`);
    check(seen.controls.includes('set <img id=injected_flag src=x>'), 'the markup-like flag is not a control');
    console.log('e2e: markup-like names from the spec and the scene are shown as text');
    await names.close();
    await stop(child);
  }
} catch (e) {
  fail(e.stack || e.message);
} finally {
  await Promise.race([browser.close(), sleep(5000)]);
  for (const c of servers) if (c.exitCode === null && c.signalCode === null) c.kill('SIGKILL');
  process.exit(process.exitCode ?? 0);
}

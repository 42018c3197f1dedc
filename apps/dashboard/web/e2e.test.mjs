// End to end in headless Chromium: serve the whiteboard scenario, load the page,
// click the board to add a stain, and watch the robot reach it, wipe it, and go
// back to the nominal wiping; the 3-D view must be rendered (not blank). The page
// runs under the server's Content-Security-Policy without a violation, and a page
// of another origin in the same browser cannot drive the loop. Then, served a spec
// whose behaviour is named like markup, the page shows the name as text.
//   node e2e.test.mjs RTLPLAN SCENARIO CHROMIUM SCREENSHOT [HOSTILE_NAMES_SCENARIO]
import { spawn } from 'node:child_process';
import { createServer } from 'node:http';
import { chromium } from 'playwright-core';

const [rtlplan, scenario, browserPath, screenshot, hostileNames] = process.argv.slice(2);
const fail = (why) => { console.error(`e2e: FAILED: ${why}`); process.exitCode = 1; };

// A server for `file`, on a free port it reports.
async function serve(file) {
  const child = spawn(rtlplan, ['serve', file, '--port', '0', '--speed', '2'], { stdio: ['ignore', 'pipe', 'inherit'] });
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
  if (!await Promise.race([stopped, new Promise((r) => setTimeout(() => r(false), 5000))])) {
    fail('rtlplan serve did not stop on SIGTERM');
    child.kill('SIGKILL');
  }
}

const { child: server, at: url } = await serve(scenario);
console.log(`e2e: serving at ${url}`);

const browser = await chromium.launch({
  executablePath: browserPath,
  args: ['--no-sandbox', '--disable-dev-shm-usage', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  page.on('pageerror', (e) => fail(`page error: ${e.message}`));
  page.on('console', (m) => { if (/Content.Security.Policy/i.test(m.text())) fail(`CSP violation: ${m.text()}`); });
  const served = await page.goto(url);
  const csp = served.headers()['content-security-policy'] || '';
  if (!csp.includes("script-src 'self'") || served.headers()['x-frame-options'] !== 'DENY') fail(`the page lacks its security headers (CSP: ${csp})`);
  await page.waitForFunction(() => document.getElementById('connection').textContent === 'connected', null, { timeout: 120000 });
  // Wait for the robot to wipe first (the scenario starts on the left half).
  await page.waitForFunction(() => ['wleft', 'wright'].includes(document.getElementById('behaviour').textContent), null, { timeout: 120000 });
  const before = await page.evaluate(() => document.getElementById('behaviour').textContent);
  console.log(`e2e: wiping (${before})`);
  // Click the board: a stain on the other side of the board from the tool.
  const at = await page.evaluate(() => window.rtlplan.project(0.45, 0.3, 0.02));
  await page.mouse.click(at.x, at.y);
  console.log(`e2e: clicked the board at (${Math.round(at.x)}, ${Math.round(at.y)})`);
  // Reach the stain, wipe it, go back to wiping.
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
  // Another site's page (served here on another loopback port, so that the browser
  // sends its requests) posts commands: the server refuses them, the loop runs on.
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
  }, url);
  await other.close();
  site.close();
  await new Promise((r) => setTimeout(r, 1000));
  if (await page.evaluate(() => document.getElementById('pause').textContent) !== 'pause') fail('a page of another origin paused the loop');
  console.log(`e2e: commands from another origin had no effect (what that page saw: ${tried})`);
  const colours = await page.evaluate(() => window.rtlplan.colours());
  console.log(`e2e: the 3-D view shows ${colours} distinct colours`);
  if (colours < 8) fail(`the 3-D view looks blank (${colours} colours)`);
  const log = await page.evaluate(() => document.getElementById('log').children.length);
  if (log < 3) fail('the event log is empty');
  await page.screenshot({ path: screenshot });
  console.log(`e2e: screenshot ${screenshot}`);
  // A behaviour named "<img id=injected src=x>": in the labels as text, no element made of it.
  if (hostileNames) {
    const { child: other, at } = await serve(hostileNames);
    try {
      const names = await browser.newPage();
      names.on('pageerror', (e) => fail(`page error: ${e.message}`));
      await names.goto(at);
      // The first state drawn: its handler writes the behaviour, then draws the automaton.
      await names.waitForFunction(() => document.getElementById('behaviour').textContent !== '—', null, { timeout: 120000 });
      await new Promise((r) => setTimeout(r, 500));
      const seen = await names.evaluate(() => ({
        injected: document.querySelectorAll('#injected, img').length,
        shown: [...document.querySelectorAll('#automaton title')].some((t) => t.textContent.includes('<img id=injected src=x>')),
        controls: [...document.querySelectorAll('#world-controls button')].map((b) => b.textContent),
      }));
      if (seen.injected !== 0) fail('a name from the spec or the scene became markup in the page');
      if (!seen.shown) fail('the markup-like name is not shown as text in the automaton');
      const option = '<img id=injected_choice src=x>: <img id=injected_option src=x>';
      if (!seen.controls.includes(option)) fail(`the scene's markup-like choice is not a control (${seen.controls})`);
      if (!seen.controls.includes('set <img id=injected_flag src=x>')) fail('the markup-like flag is not a control');
      console.log('e2e: markup-like names from the spec and the scene are shown as text');
    } finally {
      await stop(other);
    }
  }
} catch (e) {
  fail(e.message);
} finally {
  await Promise.race([browser.close(), new Promise((r) => setTimeout(r, 5000))]);
  await stop(server);
  process.exit(process.exitCode ?? 0);
}

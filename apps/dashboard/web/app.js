// The rtlplan dashboard: a three.js view of the arm and its world, controls for
// every observation of the spec, the automaton with the plan, live plots and the
// event log. State arrives by server-sent events; commands go out as JSON POSTs,
// each with the token the server put in this page. Text from the spec goes into
// the page as text (textContent, or escaped in SVG markup), never as markup.
// No inline script (the Content-Security-Policy allows only this origin's files).
import * as THREE from './three.module.js';

const $ = (id) => document.getElementById(id);
const token = document.querySelector('meta[name="rtlplan-token"]').content;
const escapeXml = (s) => String(s).replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);
const info = await (await fetch('api/info')).json();
$('scenario').textContent = `${info.scenario || info.world} — ${info.plant}`;

// --- Commands ------------------------------------------------------------------
async function command(body) {
  const r = await fetch('api/command', { method: 'POST', headers: { 'Content-Type': 'application/json', 'X-Rtlplan-Token': token }, body: JSON.stringify(body) });
  const reply = await r.json();
  if (!r.ok) addLog(`command refused (${r.status}): ${reply.message}`);
  return reply;
}

// --- Observation controls, generated from the spec ------------------------------
const obsRows = {};
for (const o of info.observations) {
  const row = document.createElement('div');
  row.className = 'obs';
  row.title = o.description;
  const name = document.createElement('span');
  name.textContent = o.name;
  const value = document.createElement('span');
  value.className = 'value';
  value.textContent = '?';
  row.append(name, value);
  const buttons = document.createElement('span');
  for (const [label, value] of [['auto', null], ['true', true], ['false', false]]) {
    const b = document.createElement('button');
    b.textContent = label;
    b.dataset.value = String(value);
    b.onclick = () => command({ type: 'observe', name: o.name, value });
    buttons.appendChild(b);
  }
  row.appendChild(buttons);
  $('observations').appendChild(row);
  obsRows[o.name] = row;
}
// --- World controls, generated from the scene: its own event vocabulary --------
const event = (e) => command({ type: 'event', event: e });
function worldButton(label, e) {  // e: the event, or a function that makes one
  const b = document.createElement('button');
  b.textContent = label;
  b.onclick = () => event(typeof e === 'function' ? e() : e);
  $('world-controls').appendChild(b);
}
worldButton('push the tool (30 N)', () => { const a = Math.random() * 2 * Math.PI; return { push: [30 * Math.cos(a), 30 * Math.sin(a), 0], duration: 0.3 }; });
for (const h of info.scene.holdables) worldButton(`knock ${h} out`, { drop: h });
for (const t of info.scene.timers) worldButton(`${t} stops`, { dry: t });
for (const f of info.scene.flags) {
  worldButton(`set ${f}`, { set: f, value: true });
  worldButton(`clear ${f}`, { set: f, value: false });
}
for (const c of info.scene.choices) for (const o of c.options) worldButton(`${c.name}: ${o}`, { choose: o, choice: c.name });
for (const p of info.scene.people) {
  worldButton(`${p} comes`, { enter: p });
  worldButton(`${p} leaves`, { leave: p });
}
const wipeable = new Set(info.scene.bodies.filter((b) => b.wipeable).map((b) => b.name));
$('hint').textContent = wipeable.size > 0
  ? `Click ${[...wipeable].join(' or ')} to drop a stain there. Drag to turn the view.`
  : 'Drag to turn the view.';
let paused = false, speed = 1;
$('pause').onclick = () => command({ type: paused ? 'resume' : 'pause' });
$('step').onclick = () => command({ type: 'step', seconds: 0.1 });
$('slower').onclick = () => command({ type: 'speed', value: Math.max(0.05, speed / 2) });
$('faster').onclick = () => command({ type: 'speed', value: Math.min(20, speed * 2) });
$('reset').onclick = () => command({ type: 'reset' });

// --- The 3-D view ---------------------------------------------------------------
const canvas = $('scene');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xdde3ea);
const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 20);
camera.up.set(0, 0, 1);
let azimuth = -0.9, elevation = 0.6, radius = 2.0;
const focus = new THREE.Vector3(0.4, 0, 0.15);
function placeCamera() {
  camera.position.set(focus.x + radius * Math.cos(elevation) * Math.cos(azimuth),
                      focus.y + radius * Math.cos(elevation) * Math.sin(azimuth),
                      focus.z + radius * Math.sin(elevation));
  camera.lookAt(focus);
}
placeCamera();
scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(1, -1, 2);
scene.add(sun);
const table = new THREE.Mesh(new THREE.PlaneGeometry(2.4, 2.4), new THREE.MeshLambertMaterial({ color: 0xa08060 }));
scene.add(table);
const grey = new THREE.MeshLambertMaterial({ color: 0xe8e8ec });
const links = [];
for (let i = 0; i < 9; ++i) {
  const m = new THREE.Mesh(new THREE.CylinderGeometry(0.04, 0.04, 1, 16), grey);
  scene.add(m);
  links.push(m);
}
const joints = [];
for (let i = 0; i < 10; ++i) {
  const m = new THREE.Mesh(new THREE.SphereGeometry(i === 9 ? 0.025 : 0.05, 16, 12), i === 9 ? new THREE.MeshLambertMaterial({ color: 0x3050c0 }) : grey);
  scene.add(m);
  joints.push(m);
}
const targetMarker = new THREE.Mesh(new THREE.SphereGeometry(0.012, 12, 8), new THREE.MeshBasicMaterial({ color: 0xd02020 }));
scene.add(targetMarker);
const worldGroup = new THREE.Group();
scene.add(worldGroup);
const up = new THREE.Vector3(0, 1, 0);
function placeBetween(mesh, a, b) {
  const d = new THREE.Vector3().subVectors(b, a);
  const len = d.length();
  mesh.visible = len > 1e-4;
  if (!mesh.visible) return;
  mesh.position.copy(a).addScaledVector(d, 0.5);
  mesh.scale.set(1, len, 1);
  mesh.quaternion.setFromUnitVectors(up, d.normalize());
}
function drawWorld(visuals) {
  worldGroup.clear();
  for (const v of visuals) {
    const colour = new THREE.Color(v.c[0], v.c[1], v.c[2]);
    const material = new THREE.MeshLambertMaterial({ color: colour, transparent: v.c[3] < 1, opacity: v.c[3] });
    let mesh;
    if (v.shape === 'box') mesh = new THREE.Mesh(new THREE.BoxGeometry(2 * v.s[0], 2 * v.s[1], 2 * v.s[2]), material);
    else if (v.shape === 'disc') { mesh = new THREE.Mesh(new THREE.CircleGeometry(v.s[0], 32), material); }
    else if (v.shape === 'sphere') mesh = new THREE.Mesh(new THREE.SphereGeometry(v.s[0], 16, 12), material);
    else if (v.shape === 'patch') mesh = new THREE.Mesh(new THREE.BoxGeometry(2 * v.s[0], 2 * v.s[1], 2 * v.s[2]), material);
    else {
      mesh = new THREE.Mesh(v.shape === 'capsule' ? new THREE.CapsuleGeometry(v.s[0], 2 * v.s[1], 8, 16)
                                                  : new THREE.CylinderGeometry(v.s[0], v.s[0], 2 * v.s[1], 24), material);
      mesh.quaternion.setFromUnitVectors(up, new THREE.Vector3(...v.axis));
    }
    mesh.position.set(...v.p);
    mesh.name = v.name;
    mesh.userData.role = v.role;
    worldGroup.add(mesh);
  }
}
function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();
// Turning the view, and clicking the board to drop a stain.
let drag = null;
canvas.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY, moved: false }; });
canvas.addEventListener('pointermove', (e) => {
  if (!drag) return;
  const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
  if (Math.abs(dx) + Math.abs(dy) > 3) drag.moved = true;
  if (drag.moved) { azimuth -= dx * 0.01; elevation = Math.min(1.5, Math.max(0.05, elevation + dy * 0.01)); drag.x = e.clientX; drag.y = e.clientY; placeCamera(); }
});
canvas.addEventListener('pointerup', (e) => {
  const clicked = drag && !drag.moved;
  drag = null;
  if (!clicked || wipeable.size === 0) return;
  const rect = canvas.getBoundingClientRect();
  const ndc = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1);
  const ray = new THREE.Raycaster();
  ray.setFromCamera(ndc, camera);
  // The first wipeable body under the pointer gets the stain.
  const hits = ray.intersectObjects(worldGroup.children.filter((m) => m.userData.role === 'body' && wipeable.has(m.name)));
  if (hits.length > 0) {
    const hit = hits[0].point;
    event({ stain: [hit.x, hit.y], on: hits[0].object.name, radius: 0.03 });
    addLog(`stain placed on ${hits[0].object.name} at (${hit.x.toFixed(2)}, ${hit.y.toFixed(2)})`);
  }
});
// For tests: where a point of the world lands on the screen.
window.rtlplan = {
  project(x, y, z) {
    const p = new THREE.Vector3(x, y, z).project(camera);
    const rect = canvas.getBoundingClientRect();
    return { x: rect.left + (p.x + 1) / 2 * rect.width, y: rect.top + (1 - p.y) / 2 * rect.height };
  },
  colours() {  // distinct colours in the rendered view (a blank view has one)
    const probe = document.createElement('canvas');
    probe.width = 64; probe.height = 48;
    const g = probe.getContext('2d');
    g.drawImage(canvas, 0, 0, 64, 48);
    const d = g.getImageData(0, 0, 64, 48).data;
    const seen = new Set();
    for (let i = 0; i < d.length; i += 4) seen.add((d[i] >> 3) << 10 | (d[i + 1] >> 3) << 5 | (d[i + 2] >> 3));
    return seen.size;
  },
  behaviours: [],
};

// --- The automaton ----------------------------------------------------------------
const svg = $('automaton');
const n = info.automaton.states;
const pos = (s) => [90 * Math.cos(2 * Math.PI * s / n - Math.PI / 2), 90 * Math.sin(2 * Math.PI * s / n - Math.PI / 2)];
function drawAutomaton(state) {
  const restricted = $('restricted').checked;
  const enabled = new Set(state.enabled.map(([a, b]) => `${a}-${b}`));
  const plan = state.plan;
  const onPlan = new Set(plan.slice(1).map((s, i) => `${plan[i]}-${s}`));
  let out = '';
  for (const e of info.automaton.edges) {
    const key = `${e.from}-${e.to}`;
    if (restricted && !enabled.has(key)) continue;
    const [x1, y1] = pos(e.from), [x2, y2] = pos(e.to);
    const colour = onPlan.has(key) ? '#d02020' : enabled.has(key) ? '#888' : '#ddd';
    if (e.from === e.to) out += `<circle cx="${x1 * 1.12}" cy="${y1 * 1.12}" r="7" fill="none" stroke="${colour}"><title>${escapeXml(e.label)}</title></circle>`;
    else out += `<line x1="${x1}" y1="${y1}" x2="${x2}" y2="${y2}" stroke="${colour}" stroke-width="${onPlan.has(key) ? 2 : 0.7}"><title>${escapeXml(e.label)}</title></line>`;
  }
  for (let s = 0; s < n; ++s) {
    const [x, y] = pos(s);
    const fill = s === state.state ? '#1f77b4' : plan.includes(s) ? '#f3b3b3' : 'white';
    out += `<circle cx="${x}" cy="${y}" r="${info.automaton.accepting[s] ? 7 : 6}" fill="${fill}" stroke="#333" stroke-width="${info.automaton.accepting[s] ? 2 : 0.8}"><title>state ${s}</title></circle>`;
    if (n <= 24) out += `<text x="${x}" y="${y + 3}" font-size="7" text-anchor="middle">${s}</text>`;
  }
  svg.innerHTML = out;
}

// --- Plots, timeline, log ---------------------------------------------------------
const history = [];
const series = [['barrier', '#2ca02c', 'B'], ['V', '#1f77b4', '√V'], ['eta', '#ff7f0e', 'η'], ['speed', '#9467bd', '|ẋ|'], ['force', '#8c564b', 'F/50']];
const palette = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#8c564b', '#e377c2', '#17becf'];
const behaviourColour = (b) => b === 'hold' ? '#bbb' : palette[info.behaviours.findIndex((x) => x.name === b) % palette.length];
function drawPlots() {
  const c = $('plots').getContext('2d');
  const w = c.canvas.width, h = c.canvas.height;
  c.clearRect(0, 0, w, h);
  if (history.length < 2) return;
  const t1 = history[history.length - 1].t, t0 = t1 - 20;
  const value = (s, key) => key === 'V' ? Math.sqrt(s.V) : key === 'force' ? s.force / 50 : key === 'barrier' ? Math.min(s.barrier, 0.3) : s[key];
  series.forEach(([key, colour, label], k) => {
    c.strokeStyle = colour;
    c.beginPath();
    history.forEach((s, i) => { const x = (s.t - t0) / 20 * w, y = h - 10 - value(s, key) * (h - 20) / 0.3; i ? c.lineTo(x, y) : c.moveTo(x, y); });
    c.stroke();
    c.fillStyle = colour;
    c.fillText(label, 8 + 40 * k, 12);
  });
  const tl = $('timeline').getContext('2d');
  tl.clearRect(0, 0, tl.canvas.width, tl.canvas.height);
  history.forEach((s) => { tl.fillStyle = behaviourColour(s.behaviour); tl.fillRect((s.t - t0) / 20 * tl.canvas.width, 10, 3, 30); });
}
function addLog(text) {
  const li = document.createElement('li');
  li.textContent = text;
  $('log').prepend(li);
}

// --- The stream -------------------------------------------------------------------
let last = null, drawnVisuals = '';
const events = new EventSource(`api/stream?token=${encodeURIComponent(token)}`);
events.onopen = () => { $('connection').textContent = 'connected'; $('connection').className = 'good'; };
events.onerror = () => { $('connection').textContent = 'disconnected'; $('connection').className = 'bad'; };
events.onmessage = (msg) => {
  const s = JSON.parse(msg.data);
  $('time').textContent = s.t.toFixed(1);
  $('behaviour').textContent = s.behaviour;
  $('status').textContent = `${s.status}, state ${s.state} of a set of ${s.state_set}`;
  paused = s.paused; speed = s.speed_factor;
  $('pause').textContent = paused ? 'resume' : 'pause';
  $('speed').textContent = speed.toFixed(2);
  for (const [name, row] of Object.entries(obsRows)) {
    const v = s.sigma[name];
    const cell = row.querySelector('.value');
    cell.textContent = v ? 'true' : 'false';
    cell.className = 'value ' + (v ? 'on' : 'off');
    const override = name in s.overrides ? String(s.overrides[name]) : 'null';
    row.querySelectorAll('button').forEach((b) => b.classList.toggle('active', b.dataset.value === override));
  }
  const j = s.joints.map((p) => new THREE.Vector3(...p));
  j.forEach((p, i) => joints[i].position.copy(p));
  for (let i = 0; i < 9; ++i) placeBetween(links[i], j[i], j[i + 1]);
  targetMarker.position.set(...s.target);
  const v = JSON.stringify(s.visuals);
  if (v !== drawnVisuals) { drawWorld(s.visuals); drawnVisuals = v; }
  if (!last || last.behaviour !== s.behaviour) {
    const seen = Object.entries(s.sigma).filter(([, x]) => x).map(([k]) => k).join(', ') || 'none';
    addLog(`t=${s.t.toFixed(2)} s: ${last ? last.behaviour : '—'} → ${s.behaviour} (observations: ${seen}; state ${s.state} → ${s.next_state}, ${s.distance} step(s) to an accepting state${s.status !== 'ok' ? ', ' + s.status : ''})`);
    window.rtlplan.behaviours.push(s.behaviour);
  }
  history.push(s);
  while (history.length && history[0].t < s.t - 20) history.shift();
  if (last && s.t < last.t) history.length = 0;  // reset
  last = s;
  drawAutomaton(s);
  drawPlots();
  renderer.render(scene, camera);
};

// The controls. Live: one override per observation of the spec (auto, true,
// false), each with its description, the scene's own events (its vocabulary: docs/scene-format.md §5), and the
// loop's time (pause, step, slower, faster, reset). Replay: a time slider, play and
// pause, and the playback speed. Every label comes from the spec or the scene, as
// text; the page's code names no world.

function button(label, onclick, value) {
  const b = document.createElement('button');
  b.textContent = label;
  b.onclick = onclick;
  if (value !== undefined) b.dataset.value = value;
  return b;
}
function heading(text) { const h = document.createElement('h2'); h.textContent = text; return h; }

export function createLiveControls(aside, info, command) {
  const rows = {};
  const observations = document.createElement('div');
  observations.id = 'observations';
  for (const o of info.observations) {
    const row = document.createElement('div');
    row.className = 'obs';
    row.title = o.description;
    const name = document.createElement('span');
    name.textContent = o.name;
    const value = document.createElement('span');
    value.className = 'value';
    value.textContent = '?';
    const buttons = document.createElement('span');
    for (const [label, v] of [['auto', null], ['true', true], ['false', false]])
      buttons.append(button(label, () => command({ type: 'observe', name: o.name, value: v }), String(v)));
    const what = document.createElement('span');
    what.className = 'obs-what';
    what.textContent = o.description || '(no description)';
    row.append(name, value, buttons, what);
    observations.append(row);
    rows[o.name] = row;
  }
  const world = document.createElement('div');
  world.id = 'world-controls';
  const event = (e) => command({ type: 'event', event: e });
  const worldButton = (label, e) => world.append(button(label, () => event(typeof e === 'function' ? e() : e)));
  worldButton('push the tool (30 N)', () => { const a = Math.random() * 2 * Math.PI; return { push: [30 * Math.cos(a), 30 * Math.sin(a), 0], duration: 0.3 }; });
  const sc = info.scene;
  for (const h of sc.holdables) worldButton(`knock ${h} out`, { drop: h });
  for (const t of sc.timers) worldButton(`${t} stops`, { dry: t });
  for (const f of sc.flags) { worldButton(`set ${f}`, { set: f, value: true }); worldButton(`clear ${f}`, { set: f, value: false }); }
  for (const c of sc.choices) for (const o of c.options) worldButton(`${c.name}: ${o}`, { choose: o, choice: c.name });
  for (const p of sc.people) { worldButton(`${p} comes`, { enter: p }); worldButton(`${p} leaves`, { leave: p }); }
  const wipeable = sc.bodies.filter((b) => b.wipeable).map((b) => b.name);
  const hint = document.createElement('p');
  hint.className = 'hint';
  hint.id = 'hint';
  hint.textContent = wipeable.length > 0 ? `Click ${wipeable.join(' or ')} in the view to drop a stain there. Drag to turn the view.` : 'Drag to turn the view.';

  const time = document.createElement('div');
  let paused = false, speed = 1;
  const pause = button('pause', () => command({ type: paused ? 'resume' : 'pause' }));
  pause.id = 'pause';
  const speedShown = document.createElement('b');
  speedShown.id = 'speed';
  speedShown.textContent = '1';
  time.append(pause,
    button('step 0.1 s', () => command({ type: 'step', seconds: 0.1 })),
    button('slower', () => command({ type: 'speed', value: Math.max(0.05, speed / 2) })),
    button('faster', () => command({ type: 'speed', value: Math.min(20, speed * 2) })),
    button('reset', () => command({ type: 'reset' })), ' × ', speedShown);
  aside.append(heading('Observations'), observations, heading('World'), world, hint, heading('Time'), time);

  return {
    show(frame) {
      paused = frame.paused; speed = frame.speed_factor;
      pause.textContent = paused ? 'resume' : 'pause';
      speedShown.textContent = speed.toFixed(2);
      for (const [name, row] of Object.entries(rows)) {
        const v = frame.sigma[name];
        const cell = row.querySelector('.value');
        cell.textContent = v ? 'true' : 'false';
        cell.className = `value ${v ? 'on' : 'off'}`;
        const override = name in frame.overrides ? String(frame.overrides[name]) : 'null';
        row.querySelectorAll('button').forEach((b) => b.classList.toggle('active', b.dataset.value === override));
      }
    },
  };
}

// The replay's clock: a slider over [0, duration], play/pause, speed; onTime(t) on
// every change. Playing advances by wall time × speed.
export function createReplayControls(bar, duration, onTime) {
  const play = button('play', () => setPlaying(!playing));
  play.id = 'play';
  const slider = document.createElement('input');
  slider.type = 'range';
  slider.id = 'slider';
  slider.min = '0';
  slider.max = String(duration);
  slider.step = '0.01';
  slider.value = '0';
  const shown = document.createElement('b');
  shown.id = 'replay-time';
  shown.textContent = '0.00';
  const speed = document.createElement('select');
  speed.id = 'replay-speed';
  for (const s of [0.25, 0.5, 1, 2, 5, 10]) {
    const o = document.createElement('option');
    o.value = String(s);
    o.textContent = `× ${s}`;
    if (s === 1) o.selected = true;
    speed.append(o);
  }
  bar.append(play, slider, 't = ', shown, ' s of ', duration.toFixed(2), ' s ', speed);
  // The time lives here: the slider only shows it (it rounds what it is given to its
  // step, and playing slowly would never leave the frame it rounded to).
  let playing = false, last = 0, time = 0;
  function set(t) {
    time = Math.min(duration, Math.max(0, t));
    slider.value = String(time);
    shown.textContent = time.toFixed(2);
    onTime(time);
  }
  slider.addEventListener('input', () => set(Number(slider.value)));
  function tick(now) {
    if (!playing) return;
    const dt = (now - last) / 1000;
    last = now;
    set(time + dt * Number(speed.value));
    if (time >= duration) setPlaying(false);
    else requestAnimationFrame(tick);
  }
  function setPlaying(p) {
    playing = p;
    play.textContent = p ? 'pause' : 'play';
    if (p) {
      if (time >= duration) set(0);
      last = performance.now();
      requestAnimationFrame(tick);
    }
  }
  return { set, time: () => time, playing: () => playing };
}

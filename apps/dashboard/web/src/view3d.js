// The 3-D view: the arm (joint positions along the chain), whatever the scene's visuals
// hold, and what the controller is doing: the tool's trail, the reference x* and the
// path it took, a running reach's ε-ball around its target, the commanded force and
// velocity as arrows at the tool, the safety barriers' volumes (each obstacle widened
// by its margin: the region the tool is kept out of), the workspace's box, a metre grid
// on the floor and the base's and the tool's frames (x red, y green, z blue). A legend
// in the corner names each. Drag to turn, the wheel to come closer; a click on a
// wipeable body calls onPick(name, point) (live only).
import * as THREE from 'three';

const UP = new THREE.Vector3(0, 1, 0);
const TRAIL_POINTS = 1200;
export const TRAIL_SECONDS = 15;  // the trails' length, s
const FORCE_SCALE = 0.03;     // m of arrow per N
const VELOCITY_SCALE = 0.5;   // m of arrow per m/s
const far = (p) => p.some((v) => Math.abs(v) > 50);  // an absent person's barrier

function textSprite(text, colour = '#b91c1c') {
  const c = document.createElement('canvas');
  c.width = 96; c.height = 64;
  const g = c.getContext('2d');
  g.fillStyle = 'rgba(255, 255, 255, 0.85)';
  g.beginPath();
  g.roundRect(8, 6, 80, 52, 12);
  g.fill();
  g.font = 'bold 42px system-ui, sans-serif';
  g.fillStyle = colour;
  g.textAlign = 'center';
  g.textBaseline = 'middle';
  g.fillText(text, 48, 34);
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(c), depthTest: false, transparent: true }));
  sprite.scale.set(0.06, 0.04, 1);
  sprite.renderOrder = 10;
  return sprite;
}
function line(colour, dashed = false) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(TRAIL_POINTS * 3), 3));
  geometry.setDrawRange(0, 0);
  const material = dashed ? new THREE.LineDashedMaterial({ color: colour, dashSize: 0.012, gapSize: 0.008 }) : new THREE.LineBasicMaterial({ color: colour });
  const l = new THREE.Line(geometry, material);
  l.frustumCulled = false;
  return l;
}
function setLine(l, points) {
  const a = l.geometry.attributes.position;
  const n = Math.min(points.length, TRAIL_POINTS);
  for (let i = 0; i < n; ++i) a.setXYZ(i, points[i][0], points[i][1], points[i][2]);
  a.needsUpdate = true;
  l.geometry.setDrawRange(0, n);
  if (l.material.isLineDashedMaterial) l.computeLineDistances();
}

export function createView(canvas, { onPick = null, pickable = new Set(), workspace = null, legend = null } = {}) {
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdde3ea);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 20);
  camera.up.set(0, 0, 1);
  let azimuth = -0.9, elevation = 0.62, radius = 1.55;
  const focus = new THREE.Vector3(0.42, 0, 0.12);
  const placeCamera = () => {
    camera.position.set(focus.x + radius * Math.cos(elevation) * Math.cos(azimuth),
      focus.y + radius * Math.cos(elevation) * Math.sin(azimuth),
      focus.z + radius * Math.sin(elevation));
    camera.lookAt(focus);
  };
  placeCamera();
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.5);
  sun.position.set(1, -1, 2);
  scene.add(sun);
  scene.add(new THREE.Mesh(new THREE.PlaneGeometry(2.4, 2.4), new THREE.MeshLambertMaterial({ color: 0xa08060 })));
  // A grid of 10 cm on the floor, and the base's frame.
  const grid = new THREE.GridHelper(2.4, 24, 0x5b4630, 0x8c7355);
  grid.rotation.x = Math.PI / 2;
  grid.position.z = 0.001;
  scene.add(grid);
  scene.add(new THREE.AxesHelper(0.25));
  if (workspace) {
    const box = new THREE.Box3(new THREE.Vector3(...workspace.min), new THREE.Vector3(...workspace.max));
    box.min.z = Math.max(box.min.z, 0);  // the floor bounds it anyway
    const helper = new THREE.Box3Helper(box, 0x64748b);
    helper.material.transparent = true;
    helper.material.opacity = 0.5;
    scene.add(helper);
  }
  const grey = new THREE.MeshLambertMaterial({ color: 0xe8e8ec });
  const links = [], joints = [];
  for (let i = 0; i < 9; ++i) {
    const m = new THREE.Mesh(new THREE.CylinderGeometry(0.04, 0.04, 1, 16), grey);
    scene.add(m);
    links.push(m);
  }
  for (let i = 0; i < 10; ++i) {
    const tool = i === 9;
    const m = new THREE.Mesh(new THREE.SphereGeometry(tool ? 0.025 : 0.05, 16, 12), tool ? new THREE.MeshLambertMaterial({ color: 0x3050c0 }) : grey);
    scene.add(m);
    joints.push(m);
  }
  const toolFrame = new THREE.AxesHelper(0.09);
  toolFrame.material.depthTest = false;
  toolFrame.renderOrder = 5;
  scene.add(toolFrame);
  // x*: the reference target, its label, and a running reach's ε-ball.
  const target = new THREE.Mesh(new THREE.SphereGeometry(0.012, 12, 8), new THREE.MeshBasicMaterial({ color: 0xd02020 }));
  scene.add(target);
  const targetLabel = textSprite('x*');
  scene.add(targetLabel);
  const ball = new THREE.Mesh(new THREE.SphereGeometry(1, 24, 16), new THREE.MeshBasicMaterial({ color: 0xd02020, transparent: true, opacity: 0.15, depthWrite: false }));
  ball.visible = false;
  scene.add(ball);
  // The trails: the tool's, and the path x* took.
  const toolTrail = line(0x1d4ed8);
  const refTrail = line(0xd02020, true);
  scene.add(toolTrail, refTrail);
  // The commanded force and velocity at the tool.
  const forceArrow = new THREE.ArrowHelper(new THREE.Vector3(0, 0, -1), new THREE.Vector3(), 0.1, 0xf59e0b, 0.025, 0.015);
  const velocityArrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.1, 0x16a34a, 0.02, 0.012);
  for (const a of [forceArrow, velocityArrow]) {
    a.line.material.depthTest = false;
    a.cone.material.depthTest = false;
    a.renderOrder = 6;
    a.visible = false;
    scene.add(a);
  }
  const world = new THREE.Group();
  scene.add(world);
  const barriers = new THREE.Group();
  scene.add(barriers);
  let drawnVisuals = null, drawnShapes = '', drawnBarriers = null;

  // The legend, with the force's and the speed's values.
  const values = {};
  if (legend) {
    const rows = [
      ['tool', 'line', '#1d4ed8', `tool trail (last ${TRAIL_SECONDS} s)`],
      ['ref', 'dash', '#d02020', 'path of the reference x*'],
      ['target', 'dot', '#d02020', 'x* (a reach: its ε-ball)'],
      ['force', 'arrow', '#f59e0b', 'commanded force (on the tool)'],
      ['velocity', 'arrow', '#16a34a', 'commanded velocity'],
      ['barriers', 'box', '#ef4444', 'barriers (kept out):'],
      ['frames', 'text', '', 'frames x, y, z: red, green, blue'],
    ];
    for (const [key, kind, colour, text] of rows) {
      const row = document.createElement('div');
      row.className = `key vk-${kind}`;
      const sw = document.createElement('span');
      sw.className = 'key-swatch';
      sw.style.setProperty('--c', colour);
      const label = document.createElement('span');
      label.textContent = text;
      const value = document.createElement('b');
      values[key] = value;
      row.append(sw, label, ' ', value);
      legend.append(row);
    }
  }

  function placeBetween(mesh, a, b) {
    const d = new THREE.Vector3().subVectors(b, a);
    const len = d.length();
    mesh.visible = len > 1e-4;
    if (!mesh.visible) return;
    mesh.position.copy(a).addScaledVector(d, 0.5);
    mesh.scale.set(1, len, 1);
    mesh.quaternion.setFromUnitVectors(UP, d.normalize());
  }
  function dispose(group) {
    group.traverse((m) => { m.geometry?.dispose(); m.material?.dispose(); });
    group.clear();
  }
  function drawWorld(visuals) {
    dispose(world);
    for (const v of visuals) {
      const material = new THREE.MeshLambertMaterial({ color: new THREE.Color(v.c[0], v.c[1], v.c[2]), transparent: v.c[3] < 1, opacity: v.c[3] });
      let geometry;
      if (v.shape === 'box' || v.shape === 'patch') geometry = new THREE.BoxGeometry(2 * v.s[0], 2 * v.s[1], 2 * v.s[2]);
      else if (v.shape === 'disc') geometry = new THREE.CircleGeometry(v.s[0], 32);
      else if (v.shape === 'sphere') geometry = new THREE.SphereGeometry(v.s[0], 16, 12);
      else if (v.shape === 'capsule') geometry = new THREE.CapsuleGeometry(v.s[0], 2 * v.s[1], 8, 16);
      else geometry = new THREE.CylinderGeometry(v.s[0], v.s[0], 2 * v.s[1], 24);
      const mesh = new THREE.Mesh(geometry, material);
      if (v.shape === 'capsule' || v.shape === 'cylinder') mesh.quaternion.setFromUnitVectors(UP, new THREE.Vector3(...v.axis));
      mesh.position.set(...v.p);
      mesh.name = v.name;
      mesh.userData.role = v.role;
      world.add(mesh);
    }
  }
  // The barriers' volumes: a half-space as a sheet over the workspace on its boundary, a
  // keep-out sphere or capsule as itself; translucent, outlined.
  const volume = new THREE.MeshBasicMaterial({ color: 0xef4444, transparent: true, opacity: 0.16, depthWrite: false, side: THREE.DoubleSide });
  const outline = new THREE.LineBasicMaterial({ color: 0xb91c1c, transparent: true, opacity: 0.7 });
  function drawBarriers(list) {
    barriers.traverse((m) => { m.geometry?.dispose(); });
    barriers.clear();
    const lo = workspace ? new THREE.Vector3(...workspace.min) : new THREE.Vector3(-0.6, -0.6, 0);
    const hi = workspace ? new THREE.Vector3(...workspace.max) : new THREE.Vector3(0.6, 0.6, 1);
    const centre = lo.clone().add(hi).multiplyScalar(0.5);
    for (const b of list) {
      let geometry, place;
      if (b.kind === 'half_space') {
        const n = new THREE.Vector3(...b.n).normalize();
        const size = hi.clone().sub(lo);
        geometry = new THREE.PlaneGeometry(Math.abs(n.z) > 0.5 ? size.x : Math.max(size.x, size.y), Math.abs(n.z) > 0.5 ? size.y : size.z);
        const p = centre.clone().addScaledVector(n, b.d - n.dot(centre));
        place = (m) => { m.position.copy(p); m.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), n); };
      } else if (b.kind === 'sphere') {
        if (far(b.a) || b.r <= 0) continue;
        geometry = new THREE.SphereGeometry(b.r, 24, 16);
        place = (m) => m.position.set(...b.a);
      } else {
        if (far(b.a) || far(b.b) || b.r <= 0) continue;
        const a = new THREE.Vector3(...b.a), e = new THREE.Vector3(...b.b);
        const d = e.clone().sub(a);
        geometry = new THREE.CapsuleGeometry(b.r, d.length(), 8, 16);
        place = (m) => { m.position.copy(a).addScaledVector(d, 0.5); if (d.length() > 1e-9) m.quaternion.setFromUnitVectors(UP, d.clone().normalize()); };
      }
      const mesh = new THREE.Mesh(geometry, volume);
      const edges = new THREE.LineSegments(new THREE.EdgesGeometry(geometry, 30), outline);
      for (const m of [mesh, edges]) { place(m); m.name = b.name; m.renderOrder = 2; barriers.add(m); }
    }
    if (values.barriers) values.barriers.textContent = list.length ? `${list.map((b) => b.name).join(', ')}` : 'none';
  }
  function resize() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (w === 0 || h === 0) return;
    const size = renderer.getSize(new THREE.Vector2());
    if (size.x !== w || size.y !== h) {
      renderer.setSize(w, h, false);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
    }
  }
  let last = null;
  // Drawn once per animation frame at most, however often the frames come: a slow
  // compositor (a software GL) sets the pace rather than falling behind.
  let pending = false;
  function render() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => { pending = false; resize(); renderer.render(scene, camera); });
  }
  // An arrow for vector v at point p: starting there (a velocity), or ending there (a
  // force on the tool, its head at the point it acts on).
  function arrow(a, p, v, scale, min, endsAt = false) {
    const len = Math.hypot(...v);
    a.visible = len > min;
    if (!a.visible) return;
    const dir = new THREE.Vector3(...v).divideScalar(len);
    const l = Math.min(0.35, Math.max(0.03, len * scale));
    a.position.copy(p);
    if (endsAt) a.position.addScaledVector(dir, -l);
    a.setDirection(dir);
    a.setLength(l, Math.min(0.035, l * 0.4), Math.min(0.022, l * 0.25));
  }
  // One frame; trail {tool, ref}: the recent positions; reach: {epsilon} when one runs.
  function update(frame, { trail = null, reach = null } = {}) {
    last = frame;
    const j = frame.joints.map((p) => new THREE.Vector3(...p));
    j.forEach((p, i) => joints[i].position.copy(p));
    for (let i = 0; i < 9; ++i) placeBetween(links[i], j[i], j[i + 1]);
    const tool = j[9];
    toolFrame.position.copy(tool);
    if (frame.R) {
      const r = frame.R;
      toolFrame.quaternion.setFromRotationMatrix(new THREE.Matrix4().set(r[0], r[1], r[2], 0, r[3], r[4], r[5], 0, r[6], r[7], r[8], 0, 0, 0, 0, 1));
    }
    target.position.set(...frame.target);
    targetLabel.position.set(frame.target[0], frame.target[1], frame.target[2] + 0.06);
    ball.visible = reach != null && reach.epsilon > 0;
    if (ball.visible) { ball.position.copy(target.position); ball.scale.setScalar(reach.epsilon); }
    if (trail) { setLine(toolTrail, trail.tool); setLine(refTrail, trail.ref); }
    if (frame.f_cmd) arrow(forceArrow, tool, frame.f_cmd, FORCE_SCALE, 0.2, true);
    arrow(velocityArrow, tool, frame.x_ref_dot, VELOCITY_SCALE, 0.005);
    if (values.force) values.force.textContent = frame.f_cmd ? `${Math.hypot(...frame.f_cmd).toFixed(1)} N` : 'not recorded';
    if (values.velocity) values.velocity.textContent = `${Math.hypot(...frame.x_ref_dot).toFixed(3)} m/s`;
    if (values.target) values.target.textContent = reach ? `ε ${reach.epsilon.toFixed(3)} m` : '';
    if (frame.barriers && frame.barriers !== drawnBarriers) {
      drawBarriers(frame.barriers);
      drawnBarriers = frame.barriers;
    }
    if (frame.visuals && frame.visuals !== drawnVisuals) {
      // The same things in new places (a held object, a person walking) move; anything
      // else (a stain wiped, something dropped) is drawn again.
      const shapes = JSON.stringify(frame.visuals.map((v) => [v.shape, v.role, v.name, v.s, v.c]));
      if (shapes === drawnShapes) {
        frame.visuals.forEach((v, i) => {
          const mesh = world.children[i];
          mesh.position.set(...v.p);
          if (v.shape === 'capsule' || v.shape === 'cylinder') mesh.quaternion.setFromUnitVectors(UP, new THREE.Vector3(...v.axis));
        });
      } else {
        drawWorld(frame.visuals);
        drawnShapes = shapes;
      }
      drawnVisuals = frame.visuals;
    }
    render();
  }
  window.addEventListener('resize', render);

  let drag = null;
  canvas.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY, moved: false }; });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    if (Math.abs(dx) + Math.abs(dy) > 3) drag.moved = true;
    if (drag.moved) {
      azimuth -= dx * 0.01;
      elevation = Math.min(1.5, Math.max(0.05, elevation + dy * 0.01));
      drag.x = e.clientX; drag.y = e.clientY;
      placeCamera();
      render();
    }
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    radius = Math.min(5, Math.max(0.4, radius * (e.deltaY < 0 ? 0.9 : 1.1)));
    placeCamera();
    render();
  }, { passive: false });
  canvas.addEventListener('pointerup', (e) => {
    const clicked = drag && !drag.moved;
    drag = null;
    if (!clicked || !onPick || pickable.size === 0) return;
    const rect = canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1);
    const ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, camera);
    // The first pickable body under the pointer.
    const hits = ray.intersectObjects(world.children.filter((m) => m.userData.role === 'body' && pickable.has(m.name)));
    if (hits.length > 0) onPick(hits[0].object.name, hits[0].point);
  });

  return {
    update,
    render,
    // Where a point of the world lands on the screen (tests).
    project(x, y, z) {
      const p = new THREE.Vector3(x, y, z).project(camera);
      const rect = canvas.getBoundingClientRect();
      return { x: rect.left + (p.x + 1) / 2 * rect.width, y: rect.top + (1 - p.y) / 2 * rect.height };
    },
    // The tool as drawn now, in world coordinates (tests).
    tool() { const p = joints[9].position; return [p.x, p.y, p.z]; },
    frame() { return last; },
    // What the view draws beside the arm and the scene (tests).
    describe() {
      return {
        trail: toolTrail.geometry.drawRange.count,
        reference: refTrail.geometry.drawRange.count,
        barriers: barriers.children.filter((m) => m.isMesh).map((m) => m.name),
        force: forceArrow.visible ? forceArrow.position.toArray() : null,
        ball: ball.visible ? ball.scale.x : null,
        target: target.position.toArray(),
      };
    },
    // Distinct colours in the rendered view (a blank view has one).
    colours() {
      const probe = document.createElement('canvas');
      probe.width = 64; probe.height = 48;
      const g = probe.getContext('2d');
      g.drawImage(canvas, 0, 0, 64, 48);
      const d = g.getImageData(0, 0, 64, 48).data;
      const seen = new Set();
      for (let i = 0; i < d.length; i += 4) seen.add((d[i] >> 3) << 10 | (d[i + 1] >> 3) << 5 | (d[i + 2] >> 3));
      return seen.size;
    },
  };
}

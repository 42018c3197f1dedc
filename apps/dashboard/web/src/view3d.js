// The 3-D view: the arm (joint positions along the chain), the reference target and
// whatever the scene's visuals hold. Drag to turn; a click on a wipeable body calls
// onPick(name, point) (live only).
import * as THREE from 'three';

const UP = new THREE.Vector3(0, 1, 0);

export function createView(canvas, { onPick = null, pickable = new Set() } = {}) {
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdde3ea);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 20);
  camera.up.set(0, 0, 1);
  let azimuth = -0.9, elevation = 0.6;
  const radius = 2.0;
  const focus = new THREE.Vector3(0.4, 0, 0.15);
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
  const target = new THREE.Mesh(new THREE.SphereGeometry(0.012, 12, 8), new THREE.MeshBasicMaterial({ color: 0xd02020 }));
  scene.add(target);
  const world = new THREE.Group();
  scene.add(world);
  let drawnVisuals = null, drawnShapes = '';

  function placeBetween(mesh, a, b) {
    const d = new THREE.Vector3().subVectors(b, a);
    const len = d.length();
    mesh.visible = len > 1e-4;
    if (!mesh.visible) return;
    mesh.position.copy(a).addScaledVector(d, 0.5);
    mesh.scale.set(1, len, 1);
    mesh.quaternion.setFromUnitVectors(UP, d.normalize());
  }
  function drawWorld(visuals) {
    for (const m of world.children) { m.geometry.dispose(); m.material.dispose(); }
    world.clear();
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
  function resize() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (w === 0 || h === 0) return;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  }
  let last = null;
  function render() { resize(); renderer.render(scene, camera); }
  function update(frame) {
    last = frame;
    const j = frame.joints.map((p) => new THREE.Vector3(...p));
    j.forEach((p, i) => joints[i].position.copy(p));
    for (let i = 0; i < 9; ++i) placeBetween(links[i], j[i], j[i + 1]);
    target.position.set(...frame.target);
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
    // Where a point of the world lands on the screen (tests).
    project(x, y, z) {
      const p = new THREE.Vector3(x, y, z).project(camera);
      const rect = canvas.getBoundingClientRect();
      return { x: rect.left + (p.x + 1) / 2 * rect.width, y: rect.top + (1 - p.y) / 2 * rect.height };
    },
    // The tool as drawn now, in world coordinates (tests).
    tool() { const p = joints[9].position; return [p.x, p.y, p.z]; },
    frame() { return last; },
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

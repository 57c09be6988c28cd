// The ihmbench trial viewer (view/trial_page.h writes the page): replays `ihmScene` with three.js.
// World z is up. Errors are shown on the page and listed in #ihm-errors, which the browser test
// reads; document.body.dataset.ready is "1" once the first frame is drawn.
'use strict';
(function () {
  const errors = [];
  function fail(message) {
    errors.push(String(message));
    const box = document.getElementById('ihm-errors');
    if (box) box.textContent = errors.join('\n');
  }
  window.addEventListener('error', (e) => fail(e.message));
  window.addEventListener('unhandledrejection', (e) => fail(e.reason));
  const consoleError = console.error.bind(console);
  console.error = (...args) => { fail(args.join(' ')); consoleError(...args); };

  const S = ihmScene;
  const COLOURS = {
    object: 0xc7b89e, palm: 0x40454d, finger: 0x80858f, hand1: 0x4d668f, fixture: 0x9e8061,
    ground: 0xc9c9c4,
    initial: 0xeb1414, desired: 0x144dff, ghost: 0x338cff, contact: 0xffcc1a,
  };
  const PHASE_COLOURS = {
    setup: '#9aa5b1', hold_initial: '#6c9bd2', execute: '#e0a030', hold_final: '#5fae6e',
  };

  // --- the page ---
  document.body.style.cssText = 'margin:0;font-family:Helvetica,Arial,sans-serif;background:#dbe3ed';
  document.body.innerHTML =
    '<div id="ihm-title" style="padding:6px 10px;font-weight:bold"></div>' +
    '<div id="ihm-view" style="position:relative;height:calc(100vh - 150px);min-height:200px"></div>' +
    '<div style="padding:4px 10px">' +
    '<button id="ihm-play">Play</button> ' +
    '<select id="ihm-speed"><option value="0.25">0.25×</option><option value="0.5">0.5×</option>' +
    '<option value="1" selected>1×</option><option value="2">2×</option><option value="4">4×</option></select> ' +
    '<label><input type="checkbox" id="ihm-follow"> follow the object</label> ' +
    '<label><input type="checkbox" id="ihm-ghost" checked> H_d ghost</label> ' +
    '<label><input type="checkbox" id="ihm-contacts" checked> contacts</label> ' +
    '<label><input type="checkbox" id="ihm-regions" checked> regions</label> ' +
    '<span id="ihm-time" style="font-family:monospace"></span></div>' +
    '<div id="ihm-timeline" style="position:relative;height:22px;margin:0 10px;background:#eee"></div>' +
    '<input id="ihm-scrub" type="range" min="0" value="0" step="1" style="width:calc(100% - 20px);margin:2px 10px">' +
    '<div id="ihm-violations" style="padding:0 10px;font-size:13px;color:#b00"></div>' +
    '<pre id="ihm-errors" style="color:#b00;padding:0 10px"></pre>';
  document.getElementById('ihm-title').textContent = S.title + '  (' + S.log + ')';

  const frames = S.times.length;
  const t0 = S.times[0], t1 = S.times[frames - 1];
  const span = Math.max(t1 - t0, 1e-6);

  // The timeline: phases as coloured spans, violations as red marks with their message.
  const timeline = document.getElementById('ihm-timeline');
  for (const [name, a, b] of S.phases) {
    const d = document.createElement('div');
    d.title = name + ' ' + a.toFixed(2) + '–' + b.toFixed(2) + ' s';
    d.style.cssText = 'position:absolute;top:0;height:100%;background:' +
      (PHASE_COLOURS[name] || '#999') + ';left:' + (100 * (a - t0) / span) + '%;width:' +
      Math.max(0.2, 100 * (b - a) / span) + '%';
    d.className = 'ihm-phase';
    d.dataset.phase = name;
    timeline.appendChild(d);
  }
  const list = document.getElementById('ihm-violations');
  for (const [a, b, label] of S.violations) {
    const d = document.createElement('div');
    d.className = 'ihm-violation';
    d.title = label;
    d.style.cssText = 'position:absolute;top:0;height:100%;background:#d01010;left:' +
      (100 * (a - t0) / span) + '%;width:' + Math.max(0.4, 100 * (b - a) / span) + '%';
    timeline.appendChild(d);
    const line = document.createElement('div');
    line.textContent = a.toFixed(2) + '–' + b.toFixed(2) + ' s  ' + label;
    line.style.cursor = 'pointer';
    line.onclick = () => seek(Math.round((a - t0) * S.fps));
    list.appendChild(line);
  }

  // --- the 3-D scene ---
  const view = document.getElementById('ihm-view');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdbe3ed);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x666666, 0.75));
  const sun = new THREE.DirectionalLight(0xffffff, 0.7);
  sun.position.set(1, -1, 2);
  scene.add(sun);
  const grid = new THREE.GridHelper(2, 40, 0x999999, 0xbbbbbb);
  grid.rotation.x = Math.PI / 2;  // in the z = 0 plane
  scene.add(grid);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.005, 50);
  camera.up.set(0, 0, 1);

  function b64floats(text) {
    const bytes = Uint8Array.from(atob(text), (c) => c.charCodeAt(0));
    return new Float32Array(bytes.buffer);
  }
  function setPose(object, p, at) {
    object.position.set(p[at], p[at + 1], p[at + 2]);
    object.quaternion.set(p[at + 4], p[at + 5], p[at + 6], p[at + 3]);  // x, y, z, w
  }
  function poseMatrix(p, at) {
    return new THREE.Matrix4().compose(new THREE.Vector3(p[at], p[at + 1], p[at + 2]),
      new THREE.Quaternion(p[at + 4], p[at + 5], p[at + 6], p[at + 3]), new THREE.Vector3(1, 1, 1));
  }

  const geometries = S.meshes.map((m) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(b64floats(m.position), 3));
    if (m.uv) g.setAttribute('uv', new THREE.BufferAttribute(b64floats(m.uv), 2));
    g.computeVertexNormals();
    return g;
  });
  const textures = S.meshes.map((m) => {
    if (!m.texture) return null;
    const t = new THREE.TextureLoader().load(m.texture, () => draw());
    t.encoding = THREE.sRGBEncoding;
    return t;
  });
  // A region as its own faces of the object's mesh, drawn just over it.
  function regionMesh(meshIndex, faces, colour) {
    const from = geometries[meshIndex].getAttribute('position').array;
    const positions = new Float32Array(faces.length * 9);
    faces.forEach((f, i) => positions.set(from.subarray(9 * f, 9 * f + 9), 9 * i));
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    g.computeVertexNormals();
    return new THREE.Mesh(g, new THREE.MeshLambertMaterial({
      color: colour, transparent: true, opacity: 0.7, polygonOffset: true,
      polygonOffsetFactor: -2, polygonOffsetUnits: -2 }));
  }
  function colourOf(body) {
    if (body.role === 'object') return COLOURS.object;
    if (body.role === 'hand') {
      if (body.hand > 0) return COLOURS.hand1;
      return body.name.includes('palm') ? COLOURS.palm : COLOURS.finger;
    }
    return body.role === 'ground' ? COLOURS.ground : COLOURS.fixture;
  }
  function partObject(part, material, body) {
    let o;
    if (part.kind === 'box') {
      o = new THREE.Mesh(new THREE.BoxGeometry(part.size[0], part.size[1], part.size[2]), material);
    } else if (part.kind === 'cylinder') {
      const g = new THREE.CylinderGeometry(part.diameter / 2, part.diameter / 2, part.length, 24);
      g.rotateX(Math.PI / 2);  // three's cylinders run along y, the log's along z
      o = new THREE.Mesh(g, material);
    } else {
      const texture = textures[part.mesh];
      const m = texture && material.opacity === 1 ?
        new THREE.MeshLambertMaterial({ map: texture }) : material;
      o = new THREE.Mesh(geometries[part.mesh], m);
      if (part.object_mesh && body.role === 'object') {
        for (const r of [regionMesh(part.mesh, S.regions.initial, COLOURS.initial),
          regionMesh(part.mesh, S.regions.desired, COLOURS.desired)]) {
          o.add(r);
          regionMeshes.push(r);
        }
      }
    }
    setPose(o, part.pose, 0);
    return o;
  }
  const regionMeshes = [];
  // A hand whose log gives only its palm's pose: the fallback palm where the palm has no shape,
  // and two fingers at the logged width where no finger of that hand is logged.
  const loggedFingers = new Set(S.bodies.filter((b) => b.role === 'hand' &&
    b.name.includes('finger') && b.poses && b.poses.length).map((b) => b.hand));
  const fallbackFingers = [];  // [hand, left mesh, right mesh]
  function addFallback(body, group) {
    const fingerMaterial = new THREE.MeshLambertMaterial({ color: body.hand > 0 ? COLOURS.hand1 : COLOURS.finger });
    if (!body.parts.length) {
      const palmMaterial = new THREE.MeshLambertMaterial({ color: body.hand > 0 ? COLOURS.hand1 : COLOURS.palm });
      for (const part of S.fallback.palm) group.add(partObject(part, palmMaterial, body));
    }
    if (loggedFingers.has(body.hand)) return;
    const f = S.fallback.finger;
    const fingers = [-1, 1].map(() => {
      const m = new THREE.Mesh(new THREE.BoxGeometry(f[0], f[1], f[2]), fingerMaterial);
      group.add(m);
      return m;
    });
    fallbackFingers.push([body.hand, fingers[0], fingers[1]]);
  }
  const groups = S.bodies.map((body) => {
    const group = new THREE.Group();
    const material = new THREE.MeshLambertMaterial({ color: colourOf(body) });
    for (const part of body.parts) group.add(partObject(part, material, body));
    if (body.role === 'hand' && body.name.endsWith('/palm')) addFallback(body, group);
    if (body.fixed) setPose(group, body.fixed, 0);
    scene.add(group);
    return group;
  });
  // The ghost: hand 0's bodies moved by the transform that takes the hand to H_d.
  const ghostMaterial = new THREE.MeshLambertMaterial({ color: COLOURS.ghost, transparent: true,
    opacity: 0.3, depthWrite: false });
  const ghost = S.bodies.map((body) => {
    if (!S.ghost || body.role !== 'hand' || body.hand !== 0 || !body.poses) return null;
    const group = new THREE.Group();
    for (const part of body.parts) group.add(partObject(part, ghostMaterial, body));
    group.matrixAutoUpdate = false;
    scene.add(group);
    return group;
  });
  const palm = S.bodies.findIndex((b) => b.name === 'hand0/palm');
  const arrows = [];
  function arrow(i) {
    while (arrows.length <= i) {
      const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.02,
        COLOURS.contact, 0.006, 0.004);
      scene.add(a);
      arrows.push(a);
    }
    return arrows[i];
  }

  // --- the camera: orbit round a target, the paths of the object and hand 0 in view ---
  const box = new THREE.Box3();
  for (const index of [S.object, palm]) {
    const p = index >= 0 ? S.bodies[index].poses : null;
    for (let i = 0; p && i + 2 < p.length; i += 7) box.expandByPoint(new THREE.Vector3(p[i], p[i + 1], p[i + 2]));
  }
  if (box.isEmpty()) box.expandByPoint(new THREE.Vector3(0, 0, 0));
  const fixedTarget = box.getCenter(new THREE.Vector3());
  const orbit = { azimuth: -0.35, elevation: 0.45, distance:
    Math.max(0.35, 1.2 * (box.getSize(new THREE.Vector3()).length() / 2 + 0.1) / Math.sin(20 * Math.PI / 180)) };
  let dragging = null;
  renderer.domElement.addEventListener('pointerdown', (e) => { dragging = [e.clientX, e.clientY]; });
  window.addEventListener('pointerup', () => { dragging = null; });
  window.addEventListener('pointermove', (e) => {
    if (!dragging) return;
    orbit.azimuth -= (e.clientX - dragging[0]) * 0.01;
    orbit.elevation = Math.max(-1.5, Math.min(1.5, orbit.elevation + (e.clientY - dragging[1]) * 0.01));
    dragging = [e.clientX, e.clientY];
    draw();
  });
  renderer.domElement.addEventListener('wheel', (e) => {
    e.preventDefault();
    orbit.distance = Math.max(0.05, Math.min(20, orbit.distance * Math.exp(e.deltaY * 0.001)));
    draw();
  }, { passive: false });

  // --- playback ---
  const scrub = document.getElementById('ihm-scrub');
  scrub.max = String(frames - 1);
  let frame = 0, playing = false, last = null;
  function seek(f) { frame = Math.max(0, Math.min(frames - 1, f)); scrub.value = String(frame); draw(); }
  scrub.addEventListener('input', () => seek(Number(scrub.value)));
  const play = document.getElementById('ihm-play');
  play.onclick = () => {
    playing = !playing;
    play.textContent = playing ? 'Pause' : 'Play';
    if (playing && frame >= frames - 1) frame = 0;
    last = null;
    if (playing) requestAnimationFrame(tick);
  };
  for (const id of ['ihm-follow', 'ihm-ghost', 'ihm-contacts', 'ihm-regions'])
    document.getElementById(id).addEventListener('change', () => draw());
  let clock = 0;
  function tick(now) {
    if (!playing) return;
    if (last !== null) clock += (now - last) / 1000 * Number(document.getElementById('ihm-speed').value);
    else clock = frame / S.fps;
    last = now;
    const f = Math.floor(clock * S.fps);
    if (f >= frames - 1) { seek(frames - 1); play.onclick(); return; }
    seek(f);
    requestAnimationFrame(tick);
  }

  function draw() {
    const w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h, false);
    renderer.domElement.style.width = w + 'px';
    renderer.domElement.style.height = h + 'px';
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
    S.bodies.forEach((body, i) => { if (body.poses && body.poses.length >= 7 * (frame + 1)) setPose(groups[i], body.poses, 7 * frame); });
    for (const [hand, left, right] of fallbackFingers) {
      const widths = S.widths[String(hand)] || [];
      const w = widths.length ? widths[Math.min(frame, widths.length - 1)] : 0;
      const half = w / 2 + S.fallback.finger[2] / 2;
      left.position.set(S.fallback.finger_x, 0, -half);
      right.position.set(S.fallback.finger_x, 0, half);
    }
    // The ghost follows the object: each hand-0 body at X_WO · H_d · X_WH⁻¹ · X_WB.
    const showGhost = document.getElementById('ihm-ghost').checked;
    for (const r of regionMeshes) r.visible = document.getElementById('ihm-regions').checked;
    const objectPoses = S.object >= 0 ? S.bodies[S.object].poses : null;
    ghost.forEach((g, i) => {
      if (!g) return;
      g.visible = showGhost && palm >= 0 && !!objectPoses;
      if (!g.visible) return;
      const X_WH = poseMatrix(S.bodies[palm].poses, 7 * frame);
      const move = poseMatrix(objectPoses, 7 * frame).multiply(poseMatrix(S.ghost, 0)).multiply(X_WH.invert());
      g.matrix.copy(move.multiply(poseMatrix(S.bodies[i].poses, 7 * frame)));
    });
    const contacts = S.contacts[frame] || [];
    const showContacts = document.getElementById('ihm-contacts').checked;
    let n = 0;
    for (let k = 0; showContacts && k + 5 < contacts.length; k += 6, ++n) {
      const force = new THREE.Vector3(contacts[k + 3], contacts[k + 4], contacts[k + 5]);
      const a = arrow(n);
      const length = Math.min(0.05, Math.max(0.008, force.length() * 0.004));
      a.position.set(contacts[k], contacts[k + 1], contacts[k + 2]);
      a.setDirection(force.lengthSq() > 0 ? force.normalize() : new THREE.Vector3(0, 0, 1));
      a.setLength(length, 0.006, 0.004);
      a.visible = true;
    }
    for (let k = n; k < arrows.length; ++k) arrows[k].visible = false;
    const follow = document.getElementById('ihm-follow').checked && objectPoses;
    const target = follow ? new THREE.Vector3(objectPoses[7 * frame], objectPoses[7 * frame + 1],
      objectPoses[7 * frame + 2]) : fixedTarget;
    camera.position.set(
      target.x + orbit.distance * Math.cos(orbit.elevation) * Math.cos(orbit.azimuth),
      target.y + orbit.distance * Math.cos(orbit.elevation) * Math.sin(orbit.azimuth),
      target.z + orbit.distance * Math.sin(orbit.elevation));
    camera.lookAt(target);
    renderer.render(scene, camera);
    const phase = S.phases.find(([, a, b]) => S.times[frame] >= a && S.times[frame] <= b);
    document.getElementById('ihm-time').textContent =
      S.times[frame].toFixed(2) + ' s / ' + t1.toFixed(2) + ' s  ' + (phase ? phase[0] : '');
  }
  window.addEventListener('resize', () => draw());
  // "#t=12.5" opens the page at that time (the report's links, the browser test); "&ghost=0",
  // "&contacts=0", "&regions=0", "&follow=1" set the boxes.
  const hash = window.location.hash;
  for (const name of ['ghost', 'contacts', 'regions', 'follow']) {
    const m = new RegExp('[#&]' + name + '=([01])').exec(hash);
    if (m) document.getElementById('ihm-' + name).checked = m[1] === '1';
  }
  const at = /[#&]t=([0-9.]+)/.exec(hash);
  if (at) frame = Math.max(0, Math.min(frames - 1, Math.round((Number(at[1]) - t0) * S.fps)));
  scrub.value = String(frame);
  try {
    draw();
    document.body.dataset.ready = '1';
  } catch (e) {
    fail(e && e.stack ? e.stack : e);
  }
})();

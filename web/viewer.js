// The live (and replay) view: the decimated point cloud, the models at their poses with
// their zones coloured, the touch point and touched zone, the read-outs, three clicks for
// the ground plane, Track / Detect again and the parameter form. Data: /api/model once,
// then server-sent events from /api/events (docs/viewer.md). The scene is in the camera
// frame (OpenCV: x right, y down, z forward, metres), seen from the camera.
import * as THREE from 'three';

const MAX_POINTS = 8000;
const ABOVE_PLANE_M = 0.01;
const $ = (id) => document.getElementById(id);

function decodeBase64(text) {
  const bytes = atob(text);
  const out = new Uint8Array(bytes.length);
  for (let i = 0; i < bytes.length; ++i) out[i] = bytes.charCodeAt(i);
  return out;
}

function post(command) {
  return fetch('/api/command', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(command) })
    .then(async (res) => {
      const body = await res.json();
      $('message').textContent = res.ok ? `sent: ${body.accepted}` : `refused: ${body.error}`;
      return res.ok;
    });
}

function makeScene(container) {
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  container.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x16181d);
  const camera = new THREE.PerspectiveCamera(49, 4 / 3, 0.05, 20);  // at the depth camera, looking along +z
  camera.up.set(0, -1, 0);
  camera.lookAt(0, 0, 1);
  scene.add(new THREE.AmbientLight(0xffffff, 0.6));
  const light = new THREE.DirectionalLight(0xffffff, 1.2);
  light.position.set(0.3, -1, -0.5);
  scene.add(light);
  const resize = () => {
    const w = container.clientWidth, h = container.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  };
  window.addEventListener('resize', resize);
  resize();
  return { renderer, scene, camera };
}

function makeCloud(scene) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * MAX_POINTS), 3));
  geometry.setAttribute('color', new THREE.BufferAttribute(new Float32Array(3 * MAX_POINTS), 3));
  geometry.setDrawRange(0, 0);
  const points = new THREE.Points(geometry, new THREE.PointsMaterial({ size: 0.006, vertexColors: true }));
  points.frustumCulled = false;
  scene.add(points);
  return points;
}

function zoneColours(object, touchedZone) {
  const byId = new Map(object.zones.map((z) => [z.id, new THREE.Color(z.color)]));
  const base = new THREE.Color(0xb0b8c0);
  const colours = new Float32Array(object.vertex_zone.length * 3);
  object.vertex_zone.forEach((id, i) => {
    let c = byId.get(id) ?? base;
    if (touchedZone !== null && id === touchedZone) c = new THREE.Color(0xffffff);
    colours.set([c.r, c.g, c.b], 3 * i);
  });
  return colours;
}

function makeModel(scene, object) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(object.vertices_m), 3));
  geometry.setAttribute('color', new THREE.BufferAttribute(zoneColours(object, null), 3));
  let mesh;
  if (object.triangles.length > 0) {
    geometry.setIndex(object.triangles);
    geometry.computeVertexNormals();
    mesh = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ vertexColors: true, transparent: true, opacity: 0.85, side: THREE.DoubleSide }));
  } else {
    mesh = new THREE.Points(geometry, new THREE.PointsMaterial({ size: 0.003, vertexColors: true }));
  }
  mesh.matrixAutoUpdate = false;
  mesh.visible = false;
  scene.add(mesh);
  const touch = new THREE.Mesh(new THREE.SphereGeometry(0.006), new THREE.MeshBasicMaterial({ color: 0xff2050 }));
  touch.visible = false;
  scene.add(touch);
  return { object, mesh, touch, touchedZone: null };
}

function poseText(o) {
  if (!o.valid) return `${o.model}: ${o.state}, no pose`;
  const t = o.translation_mm.map((v) => v.toFixed(1).padStart(8)).join(' ');
  const r = o.rotation.map((v) => v.toFixed(3).padStart(7));
  return `${o.model}: ${o.state}  quality ${o.quality.toFixed(2)}\nt (mm) ${t}\nR      ${r.slice(0, 3).join(' ')}\n       ${r.slice(3, 6).join(' ')}\n       ${r.slice(6).join(' ')}`;
}

export async function showViewer(info) {
  $('live').hidden = false;
  const viewer = makeScene($('view'));
  const cloud = makeCloud(viewer.scene);
  const models = new Map();
  let plane = null;        // {n_camera, d_m} in use
  let clicks = [];         // camera-frame points clicked
  const markers = [];
  let nUpdates = 0;
  let dirty = true;
  const state = { nFrames: 0, updatesPerSecond: 0, modelLoaded: false, lastMessage: null };
  window.touchtrackViewer = state;

  try {
    const model = await (await fetch('/api/model')).json();
    for (const object of model.objects) models.set(object.id, makeModel(viewer.scene, object));
    const nTriangles = model.objects.reduce((n, o) => n + o.triangles.length / 3, 0);
    $('model-status').textContent = `${model.objects.map((o) => o.name).join(', ')}: ${nTriangles} triangles, ${model.objects.reduce((n, o) => n + o.zones.length, 0)} zones`;
    state.modelLoaded = model.objects.length > 0;
  } catch (e) {
    $('model-status').textContent = 'no model';
  }
  $('space').textContent = info.space ?? 'thesis';
  if (info.mode === 'replay') for (const id of ['track-button', 'detect-button', 'clear-plane-button', 'apply-params']) $(id).disabled = true;

  // The parameter form.
  for (const [key, value] of Object.entries(info.params ?? {})) {
    const label = document.createElement('label');
    label.textContent = key;
    const input = document.createElement('input');
    input.name = key;
    input.value = value;
    label.appendChild(input);
    $('params-form').appendChild(label);
  }
  $('apply-params').addEventListener('click', () => {
    const settings = {};
    for (const input of $('params-form').querySelectorAll('input')) settings[input.name] = input.value;
    post({ type: 'set_params', settings });
  });
  $('track-button').addEventListener('click', () => post({ type: 'track' }));
  $('detect-button').addEventListener('click', () => post({ type: 'detect_again' }));
  $('clear-plane-button').addEventListener('click', () => { clicks = []; updateClicks(); post({ type: 'clear_plane' }); });

  // Three clicks on the cloud: the ground plane.
  const raycaster = new THREE.Raycaster();
  raycaster.params.Points.threshold = 0.015;
  function updateClicks() {
    $('clicks').textContent = `${clicks.length} of 3`;
    markers.forEach((m, i) => { m.visible = i < clicks.length; if (i < clicks.length) m.position.copy(clicks[i]); });
    dirty = true;
  }
  for (let i = 0; i < 3; ++i) {
    const m = new THREE.Mesh(new THREE.SphereGeometry(0.01), new THREE.MeshBasicMaterial({ color: 0x40ff80 }));
    m.visible = false;
    viewer.scene.add(m);
    markers.push(m);
  }
  viewer.renderer.domElement.addEventListener('click', (event) => {
    const rect = viewer.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((event.clientX - rect.left) / rect.width) * 2 - 1, -((event.clientY - rect.top) / rect.height) * 2 + 1);
    raycaster.setFromCamera(ndc, viewer.camera);
    const hits = raycaster.intersectObject(cloud);
    if (hits.length === 0) { $('message').textContent = 'no point there; click on the cloud'; return; }
    hits.sort((a, b) => a.distanceToRay - b.distanceToRay);
    const index = hits[0].index;
    const p = new THREE.Vector3().fromBufferAttribute(cloud.geometry.attributes.position, index);
    if (clicks.length >= 3) clicks = [];
    clicks.push(p);
    updateClicks();
    if (clicks.length === 3) post({ type: 'set_plane', points_camera_m: clicks.map((c) => [c.x, c.y, c.z]) });
  });
  // For tests and people: where cloud point i is on the screen (CSS pixels).
  state.screenOf = (i) => {
    const p = new THREE.Vector3().fromBufferAttribute(cloud.geometry.attributes.position, i).project(viewer.camera);
    const rect = viewer.renderer.domElement.getBoundingClientRect();
    return { x: rect.left + (p.x + 1) / 2 * rect.width, y: rect.top + (1 - p.y) / 2 * rect.height };
  };
  state.cloudSize = () => cloud.geometry.drawRange.count;

  function showCloud(c) {
    const xyz = new Int16Array(decodeBase64(c.xyz_mm).buffer);
    const rgb = c.rgb ? decodeBase64(c.rgb) : null;
    const n = Math.min(c.n, MAX_POINTS);
    const pos = cloud.geometry.attributes.position.array;
    const col = cloud.geometry.attributes.color.array;
    let nAbove = 0;
    for (let i = 0; i < n; ++i) {
      const x = xyz[3 * i] / 1000, y = xyz[3 * i + 1] / 1000, z = xyz[3 * i + 2] / 1000;
      pos[3 * i] = x; pos[3 * i + 1] = y; pos[3 * i + 2] = z;
      let r = 0.6, g = 0.6, b = 0.6;
      if (rgb) { r = rgb[3 * i] / 255; g = rgb[3 * i + 1] / 255; b = rgb[3 * i + 2] / 255; }
      if (plane) {
        const above = plane.n_camera[0] * x + plane.n_camera[1] * y + plane.n_camera[2] * z - plane.d_m > ABOVE_PLANE_M;
        if (above) { r = 1.0; g = 0.55; b = 0.1; ++nAbove; } else { r *= 0.5; g *= 0.5; b *= 0.5; }
      }
      col[3 * i] = r; col[3 * i + 1] = g; col[3 * i + 2] = b;
    }
    cloud.geometry.setDrawRange(0, n);
    cloud.geometry.attributes.position.needsUpdate = true;
    cloud.geometry.attributes.color.needsUpdate = true;
    cloud.geometry.computeBoundingSphere();
    state.nAbovePlane = nAbove;
  }

  function showObjects(objects) {
    const lines = [];
    const touches = [];
    for (const o of objects) {
      lines.push(poseText(o));
      const m = models.get(o.id);
      if (!m) continue;
      m.mesh.visible = o.valid;
      if (o.valid) m.mesh.matrix.fromArray(o.camera_T_model);
      const t = o.touch;
      const zone = t && t.touching ? t.zone_id : null;
      if (zone !== m.touchedZone) {
        m.touchedZone = zone;
        m.mesh.geometry.attributes.color.array.set(zoneColours(m.object, zone));
        m.mesh.geometry.attributes.color.needsUpdate = true;
      }
      m.touch.visible = Boolean(o.valid && t && t.contact_model_m);
      if (m.touch.visible) m.touch.position.set(...t.contact_model_m).applyMatrix4(m.mesh.matrix);
      if (t) touches.push(`${o.model}: ${t.touching ? `touching ${t.zone ?? 'no zone'}` : t.finger_found ? 'finger near' : 'no touch'}`);
    }
    $('pose').textContent = lines.length > 0 ? lines.join('\n') : 'no pose';
    $('touch').textContent = touches.length > 0 ? touches.join('; ') : '–';
    state.modelVisible = [...models.values()].some((m) => m.mesh.visible);
  }

  const events = new EventSource('/api/events');
  events.addEventListener('frame', (event) => {
    const s = JSON.parse(event.data);
    ++nUpdates;
    ++state.nFrames;
    dirty = true;
    plane = s.plane;
    $('state').textContent = s.state;
    $('frame').textContent = s.frame ?? '–';
    $('fps').textContent = s.fps.toFixed(1);
    $('latency').textContent = s.latency_ms ? `${s.latency_ms.total.toFixed(1)} ms (track ${s.latency_ms.track.toFixed(1)}, touch ${s.latency_ms.touch.toFixed(1)}, plane ${s.latency_ms.ground_plane.toFixed(1)})` : '–';
    $('plane-status').textContent = s.plane ? `${s.plane_source}: n (${s.plane.n_camera.map((v) => v.toFixed(3)).join(', ')}), d ${s.plane.d_m.toFixed(3)} m` : 'none';
    if (s.message) $('message').textContent = s.message;
    if (s.cloud) showCloud(s.cloud);
    showObjects(s.objects);
    state.last = s;
  });
  events.addEventListener('stats', (event) => {
    const s = JSON.parse(event.data);
    $('stream-stats').textContent = `${s.sent} sent, ${s.dropped} dropped`;
  });
  setInterval(() => { state.updatesPerSecond = nUpdates; $('updates').textContent = String(nUpdates); nUpdates = 0; }, 1000);
  // Drawn when something changed (a snapshot, a click), not every animation frame: software
  // WebGL (a headless or GPU-less browser) would otherwise take the CPU the tracker needs.
  const draw = () => {
    if (dirty) { viewer.renderer.render(viewer.scene, viewer.camera); dirty = false; }
    requestAnimationFrame(draw);
  };
  window.addEventListener('resize', () => { dirty = true; });
  draw();
}

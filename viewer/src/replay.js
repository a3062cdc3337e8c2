// The 3-D replay of a solo12_walk run folder (replay.html): the robot's collision shapes posed frame by
// frame (Bullet's ground truth, 50 Hz) on a gridded ground with shadows, the contact forces as arrows, the
// planned and the actual footholds, the reference velocity; a time slider, play/pause and speed; camera
// presets follow, side and top (buttons or keys 1, 2, 3). World frame: z up, metres, the ground at z = 0.
// The data is window.SOLO12_REPLAY, written by the run; `#t=5` in the address opens paused at 5 s,
// `#view=side` in that camera preset.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const data = window.SOLO12_REPLAY;
const frames = data.frames;
const nShapes = data.shapes.length;

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio);
renderer.shadowMap.enabled = true;
const view = document.getElementById('view');
view.appendChild(renderer.domElement);
const scene = new THREE.Scene();
const background = 0xf4f4f4;
scene.background = new THREE.Color(background);
scene.fog = new THREE.Fog(background, 4, 9);  // the ground fades out before its edge
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 100);
camera.up.set(0, 0, 1);
const controls = new OrbitControls(camera, renderer.domElement);
scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 2.0));

// the sun casts the shadows: it and its shadow camera (±0.6 m across the robot) follow the base
const sunOffset = new THREE.Vector3(2, -3, 5).setLength(3);
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.castShadow = true;
sun.shadow.mapSize.set(2048, 2048);
Object.assign(sun.shadow.camera, { left: -0.6, right: 0.6, top: 0.6, bottom: -0.6, near: 1, far: 5 });
sun.shadow.radius = 2;
sun.shadow.bias = -0.0005;
scene.add(sun, sun.target);

// the ground: a plane textured with a 10 cm and a 1 m grid (so that it takes the shadows too), moved under the
// robot by whole metres
const tile = document.createElement('canvas');  // 1 m², 500 px
tile.width = tile.height = 500;
const pen = tile.getContext('2d');
pen.fillStyle = '#f8f8f8';
pen.fillRect(0, 0, 500, 500);
for (let k = 0; k <= 10; ++k) {
  const major = k % 10 === 0, width = major ? 5 : 2;  // the 1 m lines on the tile's edges
  pen.fillStyle = major ? '#8c8c8c' : '#c8c8c8';
  pen.fillRect(50 * k - width / 2, 0, width, 500);
  pen.fillRect(0, 50 * k - width / 2, 500, width);
}
const gridTexture = new THREE.CanvasTexture(tile);
gridTexture.colorSpace = THREE.SRGBColorSpace;
gridTexture.wrapS = gridTexture.wrapT = THREE.RepeatWrapping;
gridTexture.repeat.set(20, 20);
gridTexture.anisotropy = renderer.capabilities.getMaxAnisotropy();
const ground = new THREE.Mesh(new THREE.PlaneGeometry(20, 20), new THREE.MeshStandardMaterial({ map: gridTexture, roughness: 1 }));
ground.receiveShadow = true;
scene.add(ground);

// shape s's pose in frame f, and points from its frame to the world's and back
function shapePose(f, s) {
  const p = f.poses, o = 7 * s;
  return { position: new THREE.Vector3(p[o], p[o + 1], p[o + 2]), quaternion: new THREE.Quaternion(p[o + 3], p[o + 4], p[o + 5], p[o + 6]) };
}
const toWorld = (pose, local) => local.clone().applyQuaternion(pose.quaternion).add(pose.position);
const toLocal = (pose, world) => world.clone().sub(pose.position).applyQuaternion(pose.quaternion.clone().invert());
const zAxis = new THREE.Vector3(0, 0, 1);
const onAxis = (z) => new THREE.Vector3(0, 0, z);

// The leg segments (cylinders along their z) stop short of their joints: the knee lies 1–1.5 cm past both
// segments' ends, the lower segment beside the upper one along the knee axis, and the foot sphere 1 cm past the
// lower segment. The joints are found from the shapes: segments with ends within 5 cm of each other meet at a
// knee, on the common perpendicular of their axes (taken in the frame where the knee bends the most); a sphere
// within 3 cm of a segment's end is its foot. Each segment is drawn reaching its knee and its foot, with a joint
// sphere at its knee and at its free end (the hip), and an axle between the two knee spheres.
const segments = [];  // { shape, radius, ends: [{ z, joint }] (in the shape's frame), axle: [from, to] | undefined }
data.shapes.forEach((s, i) => {
  if (s.type === 'Cylinder') {
    segments.push({ shape: i, radius: s.size[0], ends: [-s.size[2] / 2, s.size[2] / 2].map((z) => ({ z, joint: 'free' })) });
  }
});
const endInWorld = (segment, e) => toWorld(shapePose(frames[0], segment.shape), onAxis(segment.ends[e].z));

function locateKnee(a, ea, b, eb) {
  let bent = frames[0], sine = 0;
  for (const f of frames) {
    const s = zAxis.clone().applyQuaternion(shapePose(f, a.shape).quaternion)
      .cross(zAxis.clone().applyQuaternion(shapePose(f, b.shape).quaternion)).length();
    if (s > sine) [bent, sine] = [f, s];
  }
  if (sine < 0.1) return;  // never bent: no common perpendicular
  // the closest points of the lines pa + sa·da and pb + sb·db
  const pa = shapePose(bent, a.shape), pb = shapePose(bent, b.shape);
  const da = zAxis.clone().applyQuaternion(pa.quaternion), db = zAxis.clone().applyQuaternion(pb.quaternion);
  const w = pa.position.clone().sub(pb.position);
  const c = da.dot(db), d = da.dot(w), e = db.dot(w);
  const sa = (c * e - d) / (1 - c * c), sb = (e - c * d) / (1 - c * c);
  a.ends[ea] = { z: sa, joint: 'knee' };
  b.ends[eb] = { z: sb, joint: 'knee' };
  a.axle = [onAxis(sa), toLocal(pa, toWorld(pb, onAxis(sb)))];  // the knee axis is fixed in both segments
}

for (let i = 0; i < segments.length; ++i) {
  for (let j = i + 1; j < segments.length; ++j) {
    const [distance, ei, ej] = [[0, 0], [0, 1], [1, 0], [1, 1]]
      .map(([ei, ej]) => [endInWorld(segments[i], ei).distanceTo(endInWorld(segments[j], ej)), ei, ej])
      .reduce((x, y) => (y[0] < x[0] ? y : x));
    if (distance < 0.05) locateKnee(segments[i], ei, segments[j], ej);
  }
}
data.shapes.forEach((s, i) => {
  if (s.type !== 'Sphere') return;
  const centre = toWorld(shapePose(frames[0], i), onAxis(0));
  for (const segment of segments) {
    for (let e = 0; e < 2; ++e) {
      if (segment.ends[e].joint === 'free' && endInWorld(segment, e).distanceTo(centre) < s.size[0] + 0.03) {
        segment.ends[e] = { z: toLocal(shapePose(frames[0], segment.shape), centre).z, joint: 'foot' };
      }
    }
  }
});

// the robot: one mesh per collision shape (boxes, spheres, cylinders along their z), the joints' parts children
// of their segments'
const materials = {
  Box: new THREE.MeshStandardMaterial({ color: 0xff8c00, roughness: 0.6 }),
  Sphere: new THREE.MeshStandardMaterial({ color: 0x222222, roughness: 0.6 }),
  Cylinder: new THREE.MeshStandardMaterial({ color: 0x1f77b4, roughness: 0.6 }),
  joint: new THREE.MeshStandardMaterial({ color: 0x333333, roughness: 0.4 }),
};
function part(geometry, material, parent) {
  const m = new THREE.Mesh(geometry, material);
  m.castShadow = true;
  parent.add(m);
  return m;
}
const meshes = data.shapes.map((s, i) => {
  let g;
  if (s.type === 'Box') g = new THREE.BoxGeometry(s.size[0], s.size[1], s.size[2]);
  else if (s.type === 'Sphere') g = new THREE.SphereGeometry(s.size[0], 16, 12);
  else {
    const zs = [-s.size[2] / 2, s.size[2] / 2, ...segments.find((segment) => segment.shape === i).ends.map((e) => e.z)];
    const from = Math.min(...zs), to = Math.max(...zs);
    g = new THREE.CylinderGeometry(s.size[0], s.size[0], to - from, 16).rotateX(Math.PI / 2).translate(0, 0, (from + to) / 2);
  }
  return part(g, materials[s.type], scene);
});
for (const segment of segments) {
  const mesh = meshes[segment.shape];
  for (const end of segment.ends) {
    if (end.joint !== 'foot') part(new THREE.SphereGeometry(1.2 * segment.radius, 16, 12), materials.joint, mesh).position.copy(onAxis(end.z));
  }
  if (segment.axle) {
    const [from, to] = segment.axle;
    const axle = part(new THREE.CylinderGeometry(0.6 * segment.radius, 0.6 * segment.radius, from.distanceTo(to), 12), materials.joint, mesh);
    axle.position.copy(from).add(to).multiplyScalar(0.5);
    axle.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), to.clone().sub(from).normalize());
  }
}

// footholds: planned (green) and where the feet landed in Bullet (black), all of the run
function markers(points, color, radius) {
  const group = new THREE.Group();
  const g = new THREE.SphereGeometry(radius, 10, 8);
  const mat = new THREE.MeshBasicMaterial({ color });
  for (const p of points) {
    const m = new THREE.Mesh(g, mat);
    m.position.set(p[0], p[1], p[2]);
    group.add(m);
  }
  scene.add(group);
}
markers(data.plannedFootholds, 0x2ca02c, 0.008);
markers(data.actualFootholds, 0x000000, 0.006);

// contact forces (Bullet) as arrows from the feet, 1 cm per newton; the reference velocity from the base
const forceArrows = [0, 1, 2, 3].map(() => {
  const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, 0xd62728, 0.02, 0.012);
  scene.add(a);
  return a;
});
const referenceArrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.1, 0x9467bd, 0.03, 0.02);
scene.add(referenceArrow);

const slider = document.getElementById('time');
const label = document.getElementById('label');
const play = document.getElementById('play');
const speed = document.getElementById('speed');
const state = document.getElementById('state');
slider.max = String(frames.length - 1);

let index = 0;
const followed = new THREE.Vector3();

function show(i) {
  index = Math.max(0, Math.min(frames.length - 1, i));
  const f = frames[index];
  for (let s = 0; s < nShapes; ++s) {
    const o = 7 * s;
    meshes[s].position.set(f.poses[o], f.poses[o + 1], f.poses[o + 2]);
    meshes[s].quaternion.set(f.poses[o + 3], f.poses[o + 4], f.poses[o + 5], f.poses[o + 6]);
  }
  for (let i = 0; i < 4; ++i) {
    const force = new THREE.Vector3(f.forces[3 * i], f.forces[3 * i + 1], f.forces[3 * i + 2]);
    const n = force.length();
    forceArrows[i].visible = n > 0.5;
    if (n > 0.5) {
      forceArrows[i].position.set(f.feet[3 * i], f.feet[3 * i + 1], f.feet[3 * i + 2]);
      forceArrows[i].setDirection(force.clone().normalize());
      forceArrows[i].setLength(0.01 * n, 0.02, 0.012);
    }
  }
  const base = new THREE.Vector3(f.base[0], f.base[1], f.base[2]);
  const c = Math.cos(f.base[3]), s = Math.sin(f.base[3]);
  const ref = new THREE.Vector3(c * f.reference[0] - s * f.reference[1], s * f.reference[0] + c * f.reference[1], 0);
  referenceArrow.visible = ref.length() > 1e-3;
  if (referenceArrow.visible) {
    referenceArrow.position.copy(base).add(new THREE.Vector3(0, 0, 0.1));
    referenceArrow.setDirection(ref.clone().normalize());
    referenceArrow.setLength(0.3 * ref.length() + 0.05, 0.03, 0.02);
  }
  // the camera follows the base, keeping the user's orbit; so do the sun and the ground
  const delta = base.clone().sub(followed);
  camera.position.add(delta);
  controls.target.add(delta);
  followed.copy(base);
  sun.target.position.copy(base);
  sun.position.copy(base).add(sunOffset);
  ground.position.set(Math.round(base.x), Math.round(base.y), 0);
  slider.value = String(index);
  label.textContent = `t = ${f.t.toFixed(2)} s (walking ${f.walkTime.toFixed(2)} s), v* = (${f.reference[0].toFixed(2)}, ${f.reference[1].toFixed(2)}) m/s, ω* = ${f.reference[2].toFixed(2)} rad/s`;
  state.textContent = JSON.stringify({ index, t: f.t, base: f.base });
}

// camera presets: the camera's offset from the base (followed by all of them, the user's orbit kept)
const presets = {
  follow: new THREE.Vector3(0.9, -1.2, 0.7),  // 3/4 from the front right
  side: new THREE.Vector3(0, -1.5, 0.2),  // from the right, a little above: x to the right on the screen
  top: new THREE.Vector3(0, -0.01, 1.8),  // from above (a hair off the vertical, for the orbit): x right, y up
};
const presetButtons = new Map();
Object.keys(presets).forEach((name, i) => {
  const b = document.createElement('button');
  b.textContent = `${i + 1} ${name}`;
  b.title = `camera: ${name} (key ${i + 1})`;
  b.onclick = () => usePreset(name);
  label.before(b);
  presetButtons.set(name, b);
});
function usePreset(name) {
  camera.position.copy(followed).add(presets[name]);
  controls.target.copy(followed);
  controls.update();
  for (const [n, b] of presetButtons) b.style.fontWeight = n === name ? 'bold' : '';
}
window.addEventListener('keydown', (e) => {
  const name = Object.keys(presets)[Number(e.key) - 1];
  // not when choosing a speed: the select takes digits too
  if (name && !e.ctrlKey && !e.altKey && !e.metaKey && !(e.target instanceof HTMLSelectElement)) usePreset(name);
});

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, false);
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}

const first = frames[0].base;
followed.set(first[0], first[1], first[2]);
usePreset('follow');

slider.addEventListener('input', () => show(parseInt(slider.value, 10)));
show(0);
// `#t=5`: open paused at 5 s, scrubbed there through the slider (as a user would drag it); `#view=top`: that
// preset's button clicked
const hash = new URLSearchParams(window.location.hash.slice(1));
let playing = !hash.has('t');
if (hash.has('t')) {
  const t = parseFloat(hash.get('t'));
  const i = frames.findIndex((f) => f.t >= t - 1e-9);
  slider.value = String(i >= 0 ? i : frames.length - 1);
  slider.dispatchEvent(new Event('input'));
}
presetButtons.get(hash.get('view'))?.click();
play.textContent = playing ? 'pause' : 'play';
play.onclick = () => {
  playing = !playing;
  play.textContent = playing ? 'pause' : 'play';
};
window.addEventListener('resize', resize);
resize();
renderer.render(scene, camera);

let last = performance.now(), clock = 0;
function tick(now) {
  const dt = (now - last) / 1000;
  last = now;
  if (playing) {
    clock += dt * parseFloat(speed.value);
    const step = data.frameSeconds;
    while (clock >= step) {
      clock -= step;
      show(index + 1 >= frames.length ? 0 : index + 1);
    }
  }
  controls.update();
  renderer.render(scene, camera);
  requestAnimationFrame(tick);
}
requestAnimationFrame(tick);

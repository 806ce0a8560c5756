// The replay page of one quadtool-fmu run: the CSV's frames (embedded in the page as JSON by
// build-scripts/replay.py) drawn with three.js in N-E-D, D down. The page shows the recorded
// numbers as they are: a frame is a CSV row, nothing is interpolated or recomputed, so
// `window.replay.state()` after `seek(t)` holds the CSV's values at the frame time.
import {
  AmbientLight, BoxGeometry, BufferAttribute, BufferGeometry, Color, ConeGeometry, CylinderGeometry,
  DirectionalLight, GridHelper, Group, Line, LineBasicMaterial, Matrix4, Mesh,
  MeshLambertMaterial, PerspectiveCamera, Quaternion, Scene, SphereGeometry, Vector3, WebGLRenderer,
} from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const BACKGROUND = 0xe9eef3;
const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4];

const scriptStart = performance.now();
const data = JSON.parse(document.getElementById("replay-data").textContent);
const frames = data.frames;
const count = frames.t.length;
const duration = count ? frames.t[count - 1] - frames.t[0] : 0;

// -- the scene --------------------------------------------------------------------------
const view = document.getElementById("view");
const renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
const rendererMade = performance.now();
renderer.setPixelRatio(1);
renderer.setClearColor(BACKGROUND);
view.appendChild(renderer.domElement);
const scene = new Scene();
scene.background = new Color(BACKGROUND);
scene.add(new AmbientLight(0xffffff, 1.6));
const sun = new DirectionalLight(0xffffff, 1.8);
sun.position.set(-2, -1, -6); // above (D < 0), from the south-west
scene.add(sun);

const camera = new PerspectiveCamera(45, 1, 0.01, 500);
camera.up.set(0, 0, -1); // N-E-D: "up" on screen is -D

const extent = data.extent; // {min: [n,e,d], max: [n,e,d]} of everything drawn, from the page writer
const centre = new Vector3().fromArray(extent.min).add(new Vector3().fromArray(extent.max)).multiplyScalar(0.5);
const size = new Vector3().fromArray(extent.max).sub(new Vector3().fromArray(extent.min)).length();

// An arrow: a shaft and a cone (one Lambert shader for every mesh keeps the software
// renderer's shader compiles, most of a page's start-up, few).
const shaftGeometry = new CylinderGeometry(1, 1, 1, 10).translate(0, 0.5, 0);
const headGeometry = new ConeGeometry(1, 1, 14).translate(0, -0.5, 0);
const yAxis = new Vector3(0, 1, 0);
class Arrow extends Group {
  constructor(color, radius = 0.008) {
    super();
    const material = new MeshLambertMaterial({ color });
    this.shaft = new Mesh(shaftGeometry, material);
    this.head = new Mesh(headGeometry, material);
    this.radius = radius;
    this.add(this.shaft, this.head);
  }

  set(origin, direction, length) {
    const head = Math.min(0.06, 0.4 * length);
    this.position.copy(origin);
    this.quaternion.copy(new Quaternion().setFromUnitVectors(yAxis, direction.clone().normalize()));
    this.shaft.scale.set(this.radius, length - head, this.radius);
    this.head.scale.set(2.6 * this.radius, head, 2.6 * this.radius);
    this.head.position.set(0, length, 0);
    return this;
  }
}

// The ground: a grid at D = ground (below everything drawn), 0.5 m cells.
const cells = Math.max(8, 2 * Math.ceil(size / 0.5));
const grid = new GridHelper(cells * 0.5, cells, 0x9aa7b4, 0xc9d2db);
grid.rotation.x = Math.PI / 2; // GridHelper lies in x-z; turn it into the N-E plane
grid.position.set(Math.round(centre.x * 2) / 2, Math.round(centre.y * 2) / 2, data.ground);
scene.add(grid);
const origin = new Vector3(grid.position.x, grid.position.y, data.ground);
scene.add(new Arrow(0xb03030, 0.004).set(origin, new Vector3(1, 0, 0), 0.4), new Arrow(0x606a74, 0.004).set(origin, new Vector3(0, 1, 0), 0.4));

function polyline(points, material) {
  const geometry = new BufferGeometry();
  geometry.setAttribute("position", new BufferAttribute(new Float32Array(points.flat()), 3));
  return new Line(geometry, material);
}

// The desired path (the trajectory's y_d, if recorded) and the tool tip's trail so far.
if (data.desired_path) {
  scene.add(polyline(data.desired_path, new LineBasicMaterial({ color: 0x2f8f3a })));
}
const trail = count ? polyline(frames.y, new LineBasicMaterial({ color: 0xd0661c })) : null;
if (trail) scene.add(trail);

// The work site: a marker at y_s with a post down to the ground.
const metal = new MeshLambertMaterial({ color: 0x5d6670 });
if (data.work_site) {
  const site = new Vector3().fromArray(data.work_site);
  const marker = new Mesh(new BoxGeometry(0.07, 0.07, 0.07), new MeshLambertMaterial({ color: 0x8a93a0, transparent: true, opacity: 0.55 }));
  marker.position.copy(site);
  scene.add(marker);
  const height = data.ground - site.z;
  if (height > 0.05) {
    const post = new Mesh(new CylinderGeometry(0.008, 0.008, height - 0.035, 8), metal);
    post.rotation.x = Math.PI / 2;
    post.position.set(site.x, site.y, site.z + 0.035 + (height - 0.035) / 2);
    scene.add(post);
  }
}

// The vehicle, in its body frame (F-R-D): hub, four arms in an X (rotor i at
// l (cos psi_i, sin psi_i, 0), psi_i = 45, 135, 225, 315 deg, the RotorMixer's layout) and rotors.
const vehicle = new Group();
vehicle.matrixAutoUpdate = false;
const arm = data.arm_length;
const hubRadius = 0.22 * arm;
const hub = new Mesh(new CylinderGeometry(hubRadius, hubRadius, 0.35 * hubRadius * 2, 24), new MeshLambertMaterial({ color: 0x2b3440 }));
hub.rotation.x = Math.PI / 2; // cylinder axis along body D
vehicle.add(hub);
const nose = new Mesh(new BoxGeometry(hubRadius, 0.35 * hubRadius, 0.3 * hubRadius), new MeshLambertMaterial({ color: 0xc0392b }));
nose.position.set(hubRadius * 1.2, 0, 0); // marks body forward
vehicle.add(nose);
const rotorRadius = 0.42 * arm;
const psi = [45, 135, 225, 315].map((deg) => (deg * Math.PI) / 180);
const rotorCentres = psi.map((p) => new Vector3(arm * Math.cos(p), arm * Math.sin(p), -0.25 * hubRadius));
psi.forEach((p, i) => {
  const beam = new Mesh(new BoxGeometry(arm, 0.06 * arm, 0.06 * arm), metal);
  beam.position.set((arm / 2) * Math.cos(p), (arm / 2) * Math.sin(p), 0);
  beam.rotation.z = p;
  vehicle.add(beam);
  const disc = new Mesh(new CylinderGeometry(rotorRadius, rotorRadius, 0.01, 32),
    new MeshLambertMaterial({ color: i % 2 ? 0x3b82c4 : 0xe0a020, transparent: true, opacity: 0.7 }));
  disc.rotation.x = Math.PI / 2;
  disc.position.copy(rotorCentres[i]);
  vehicle.add(disc);
});
scene.add(vehicle);

// The tool, from the centre of mass x to the tip y (both world points from the CSV).
const tool = new Mesh(new CylinderGeometry(0.008, 0.008, 1, 8), new MeshLambertMaterial({ color: 0xd0661c }));
tool.matrixAutoUpdate = false;
scene.add(tool);
const tip = new Mesh(new SphereGeometry(0.018, 16, 12), new MeshLambertMaterial({ color: 0xa03a00 }));
scene.add(tip);

// Force arrows: each scale fixed per page (legend), so lengths compare across frames.
function arrow(color) {
  const a = new Arrow(color);
  a.visible = false;
  scene.add(a);
  return a;
}
const contactArrow = arrow(0x9b2fae);
const thrustArrows = frames.f_rotor ? [0, 1, 2, 3].map(() => arrow(0x1f6fb2)) : [];
const lambdaArrow = !frames.f_rotor && frames.lambda ? arrow(0x1f6fb2) : null;

function setArrow(a, origin, direction, magnitude, scale) {
  const length = Math.abs(magnitude) * scale;
  a.visible = length > 1e-4;
  if (a.visible) a.set(origin, direction.clone().multiplyScalar(Math.sign(magnitude)), length);
}

// -- a frame ------------------------------------------------------------------------------
let index = 0;
let time = count ? frames.t[0] : 0;
const R = new Matrix4();
const bodyUp = new Vector3();

function frameAt(t) {
  // The last frame at or before t (a frame time itself gives that frame).
  if (!count) return 0;
  let lo = 0;
  let hi = count - 1;
  if (t >= frames.t[hi]) return hi;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (frames.t[mid] <= t + 1e-12) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

function pose(i) {
  if (!count) return { x: data.start_pose.x, R: data.start_pose.R, y: data.start_pose.y };
  return { x: frames.x[i], R: frames.R[i], y: frames.y[i] };
}

function place(i) {
  const { x, R: r, y } = pose(i);
  R.set(r[0][0], r[0][1], r[0][2], x[0], r[1][0], r[1][1], r[1][2], x[1], r[2][0], r[2][1], r[2][2], x[2], 0, 0, 0, 1);
  vehicle.matrix.copy(R);
  vehicle.matrixWorldNeedsUpdate = true;
  const from = new Vector3().fromArray(x);
  const to = new Vector3().fromArray(y);
  const along = to.clone().sub(from);
  const length = along.length();
  const m = new Matrix4();
  if (length > 1e-9) {
    const q = new Matrix4().lookAt(from, to, Math.abs(along.clone().normalize().z) > 0.99 ? new Vector3(1, 0, 0) : new Vector3(0, 0, -1));
    // lookAt points -z at the target; the cylinder's axis is y: turn y onto -z.
    m.copy(q).multiply(new Matrix4().makeRotationX(-Math.PI / 2)).multiply(new Matrix4().makeScale(1, length, 1));
  }
  m.setPosition(from.clone().add(to).multiplyScalar(0.5));
  tool.matrix.copy(m);
  tool.matrixWorldNeedsUpdate = true;
  tip.position.copy(to);
  if (trail) trail.geometry.setDrawRange(0, i + 1);
  if (!count) return;
  bodyUp.set(-r[0][2], -r[1][2], -r[2][2]); // -b3: the thrust's direction
  if (frames.f_e) {
    const f = new Vector3().fromArray(frames.f_e[i]);
    setArrow(contactArrow, to, f.lengthSq() > 0 ? f : new Vector3(1, 0, 0), f.length(), data.scales.force);
  }
  thrustArrows.forEach((a, k) => {
    const at = rotorCentres[k].clone().applyMatrix4(R);
    setArrow(a, at, bodyUp, frames.f_rotor[i][k], data.scales.rotor);
  });
  if (lambdaArrow) setArrow(lambdaArrow, from, bodyUp, frames.lambda[i], data.scales.lambda);
}

// -- readout and controls --------------------------------------------------------------
const $ = (id) => document.getElementById(id);
const slider = $("time");
const playButton = $("play");
const speedSelect = $("speed");
const cameraSelect = $("camera");
slider.max = String(Math.max(count - 1, 0));
SPEEDS.forEach((s) => {
  const option = document.createElement("option");
  option.value = String(s);
  option.textContent = `${s}×`;
  if (s === 1) option.selected = true;
  speedSelect.appendChild(option);
});

const fmt = (v, digits, unit = "") => (v === undefined || v === null ? "–" : `${v.toFixed(digits)}${unit}`);
function readout(i) {
  const cells = { t: fmt(count ? frames.t[i] : 0, 3, " s") };
  cells.fe = frames.f_e ? fmt(Math.hypot(...frames.f_e[i]), 3, " N") : "–";
  cells.lambda = frames.lambda ? fmt(frames.lambda[i], 3, " N") : "–";
  cells.theta = frames.theta ? fmt((frames.theta[i] * 180) / Math.PI, 1, "°") : "–";
  if (frames.theta && frames.theta_d) cells.theta += ` (desired ${fmt((frames.theta_d[i] * 180) / Math.PI, 1, "°")})`;
  const stages = ["none", "yaw", "yaw + roll/pitch", "all torque + thrust"];
  if (frames.saturated || frames.give_up) {
    // The mixer's give_up stage (0: nothing given up) says as much as its saturated flag.
    const on = frames.saturated ? frames.saturated[i] : frames.give_up[i] > 0;
    cells.sat = on ? `yes${frames.give_up ? ` (gave up ${stages[frames.give_up[i]] ?? frames.give_up[i]})` : ""}` : "no";
  } else cells.sat = "– (no mixer)";
  cells.rotors = frames.f_rotor ? frames.f_rotor[i].map((f) => f.toFixed(2)).join(" / ") + " N" : null;
  for (const [key, value] of Object.entries(cells)) {
    const cell = $(`r-${key}`);
    if (cell && value !== null) cell.textContent = value;
  }
}

// Camera: orbit about the scene's centre, or follow (the orbit's target moves with x).
const controls = new OrbitControls(camera, renderer.domElement);
const home = new Vector3(-0.9, -1.6, -0.7).normalize().multiplyScalar(Math.max(1.0, 0.7 * size));
const startTarget = data.follow ? new Vector3().fromArray(pose(0).x) : centre;
camera.position.copy(startTarget).add(data.follow ? home.clone().normalize().multiplyScalar(1.6) : home);
controls.target.copy(startTarget);
controls.update();
let follow = data.follow;
cameraSelect.value = follow ? "follow" : "orbit";
let lastFollowed = new Vector3().fromArray(pose(0).x);

function aim(i) {
  if (!follow) return;
  const x = new Vector3().fromArray(pose(i).x);
  const shift = x.clone().sub(lastFollowed);
  camera.position.add(shift);
  controls.target.add(shift);
  lastFollowed = x;
  controls.update();
}

function resize() {
  const w = view.clientWidth;
  const h = view.clientHeight;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = `${w}px`;
  renderer.domElement.style.height = `${h}px`;
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
window.addEventListener("resize", () => {
  resize();
  render();
});

function render() {
  renderer.render(scene, camera);
}

function show(i) {
  index = i;
  place(i);
  aim(i);
  readout(i);
  slider.value = String(i);
  render();
}

// -- playback -------------------------------------------------------------------------------
let playing = false;
let lastWall = 0;
function tick(now) {
  if (!playing) return;
  const speed = Number(speedSelect.value);
  time += ((now - lastWall) / 1000) * speed;
  lastWall = now;
  if (time >= frames.t[count - 1]) {
    time = frames.t[count - 1];
    playing = false;
    playButton.textContent = "▶ play";
  }
  show(frameAt(time));
  if (playing) requestAnimationFrame(tick);
}
function setPlaying(on) {
  playing = on && count > 1;
  playButton.textContent = playing ? "❚❚ pause" : "▶ play";
  if (playing) {
    if (index >= count - 1) time = frames.t[0];
    lastWall = performance.now();
    requestAnimationFrame(tick);
  }
}
playButton.addEventListener("click", () => setPlaying(!playing));
slider.addEventListener("input", () => {
  setPlaying(false);
  time = frames.t[Number(slider.value)];
  show(Number(slider.value));
});
cameraSelect.addEventListener("change", () => {
  follow = cameraSelect.value === "follow";
  lastFollowed = new Vector3().fromArray(pose(index).x);
  if (follow) {
    // Centre the orbit on the vehicle, keeping the viewing direction.
    const offset = camera.position.clone().sub(controls.target);
    controls.target.copy(lastFollowed);
    camera.position.copy(lastFollowed).add(offset.setLength(Math.min(offset.length(), 1.6)));
    controls.update();
  }
  render();
});
controls.addEventListener("change", render);
window.addEventListener("keydown", (e) => {
  if (e.key === " ") {
    e.preventDefault();
    setPlaying(!playing);
  }
});

// -- for tests and for scripts ---------------------------------------------------------
function state() {
  if (!count) return null;
  const i = index;
  const pick = (name) => (frames[name] ? frames[name][i] : null);
  return {
    t: frames.t[i], x: frames.x[i], R: frames.R[i], y: frames.y[i], f_e: pick("f_e"),
    f_rotor: pick("f_rotor"), lambda: pick("lambda"), theta: pick("theta"), saturated: pick("saturated"),
    give_up: pick("give_up"),
  };
}

// The screen box (CSS pixels) of the vehicle's body (hub, arms, rotors), for the tests'
// "is it on screen" check.
function vehicleBox() {
  vehicle.updateMatrixWorld(true);
  const corners = [];
  vehicle.traverse((o) => {
    if (!o.geometry) return;
    o.geometry.computeBoundingBox();
    const b = o.geometry.boundingBox;
    for (const cx of [b.min.x, b.max.x]) for (const cy of [b.min.y, b.max.y]) for (const cz of [b.min.z, b.max.z]) {
      corners.push(new Vector3(cx, cy, cz).applyMatrix4(o.matrixWorld).project(camera));
    }
  });
  const w = view.clientWidth;
  const h = view.clientHeight;
  const xs = corners.map((p) => ((p.x + 1) / 2) * w);
  const ys = corners.map((p) => ((1 - p.y) / 2) * h);
  return { left: Math.min(...xs), right: Math.max(...xs), top: Math.min(...ys), bottom: Math.max(...ys), width: w, height: h };
}

window.replay = {
  duration,
  times: frames.t,
  seek(t) {
    setPlaying(false);
    const i = frameAt(t);
    time = count ? frames.t[i] : 0;
    show(i);
    return count ? frames.t[i] : null;
  },
  state,
  play: () => setPlaying(true),
  pause: () => setPlaying(false),
  setCamera(mode) {
    cameraSelect.value = mode;
    cameraSelect.dispatchEvent(new Event("change"));
  },
  setVehicleVisible(on) {
    vehicle.visible = on;
    tool.visible = on;
    tip.visible = on;
    render();
  },
  vehicleBox,
  setOverlays(on) {
    for (const id of ["readout", "legend"]) $(id).style.visibility = on ? "visible" : "hidden";
  },
  timing: {},
};

const sceneBuilt = performance.now();
resize();
show(0);
// Milliseconds since navigation start: the page's script ran, the first frame was drawn.
window.replay.timing.firstFrame = performance.now();
Object.assign(window.replay.timing, { scriptStart, rendererMade, sceneBuilt });
if (count > 1 && !/[#&]paused\b/.test(location.hash)) setPlaying(true);

// gltf-resample view: plays A and B, draws B's error against A over time, keeps
// `view-state` current. The data comes from the two JSON elements the tool writes.
import * as THREE from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import { MeshoptDecoder } from "three/addons/libs/meshopt_decoder.module.js";

const data = JSON.parse(document.getElementById("view-data").textContent);
const files = JSON.parse(document.getElementById("view-files").textContent);
const $ = (id) => document.getElementById(id);
const PATH_ORDER = ["translation", "rotation", "scale", "weights", "pointer"];

const state = {
  loaded: files.map(() => false),
  webgl: false,
  clip: null,
  time: 0,
  duration: 0,
  played: 0,
  playing: true,
  speed: 1,
  mode: "side",
  error_points: 0,
  max_error: {},
  selected: null,
  errors: window.viewErrors,
};
let lastPublished = "";
function publish() {
  state.errors = window.viewErrors;
  const text = JSON.stringify(state);
  if (text !== lastPublished) {
    $("view-state").textContent = text;
    lastPublished = text;
  }
}
function fail(what, e) {
  window.viewErrors.push(what + ": " + (e && e.message ? e.message : String(e)));
  publish();
}

// ---- numbers for people -------------------------------------------------------------

function num(x) {
  if (x === null || x === undefined) return "–";
  if (x === 0) return "0";
  const a = Math.abs(x);
  if (a >= 1000 || a < 1e-3) return x.toExponential(2);
  return x.toPrecision(3);
}
function bytes(n) {
  if (n === null || n === undefined) return "–";
  if (n < 1024) return n + " B";
  if (n < 1 << 20) return (n / 1024).toFixed(1) + " KB";
  return (n / (1 << 20)).toFixed(2) + " MB";
}
function text(tag, content, cls) {
  const el = document.createElement(tag);
  el.textContent = content;
  if (cls) el.className = cls;
  return el;
}

// ---- header ----------------------------------------------------------------------------

function figures() {
  const h = data.header;
  const out = $("figures");
  const add = (label, value) => {
    const span = document.createElement("span");
    span.append(label + " ", text("b", value));
    out.append(span);
  };
  const [a, b] = data.files;
  add("A", `${a.name} (${bytes(a.bytes)})`);
  if (b) add("B", `${b.name} (${bytes(b.bytes)})`);
  if (h.method) add("method", String(h.method));
  if (h.du !== null && h.du !== undefined) add("ΔU", String(h.du));
  if (h.fps !== null && h.fps !== undefined) add("rate", h.fps + " fps");
  if (h.tolerance) {
    const t = h.tolerance;
    const spec = t.world
      ? `world ${num(t.world)} scene units a node`
      : ["translation", "rotation", "scale", "weights", "pointer"]
          .filter((p) => t[p] !== undefined).map((p) => `${p} ${num(t[p])}`).join(", ");
    add("tolerance", spec);
  }
  if (h.quantize) add("quantized", "yes");
  if (h.keys_in !== null && h.keys_in !== undefined) add("keys", `${h.keys_in} → ${h.keys_out}`);
  if (h.animation_bytes_in !== null && h.animation_bytes_in !== undefined) {
    const right = h.animation_bytes_out === null || h.animation_bytes_out === undefined
      ? "" : " → " + bytes(h.animation_bytes_out);
    add("animation data", bytes(h.animation_bytes_in) + right);
  }
  if (h.world_max !== null && h.world_max !== undefined) {
    add("world error", `${num(h.world_max)} (shell ${num(h.world_shell)})`);
  }
  if (!h.from_report && b) add("", "(counted from the files; give --report for the run's settings)");
  $("label-a").textContent = "A: " + a.name;
  if (b) {
    $("label-b").textContent = "B: " + b.name;
  } else {
    $("label-b").style.display = "none";
    $("mode-label").style.display = "none";
  }
}

// ---- loading ---------------------------------------------------------------------------

function decode(base64) {
  const s = atob(base64);
  const out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; i++) out[i] = s.charCodeAt(i);
  return out;
}

function load(file) {
  return new Promise((resolve, reject) => {
    const manager = new THREE.LoadingManager();
    const urls = {};
    for (const [uri, payload] of Object.entries(file.resources)) {
      urls[uri] = URL.createObjectURL(new Blob([decode(payload)]));
    }
    manager.setURLModifier((url) => urls[url] || url);
    const main = decode(file.main);
    const glb = main[0] === 0x67 && main[1] === 0x6c && main[2] === 0x54 && main[3] === 0x46;
    const body = glb ? main.buffer : new TextDecoder().decode(main);
    new GLTFLoader(manager).setMeshoptDecoder(MeshoptDecoder).parse(body, "", resolve, reject);
  });
}

/// One file on its own scene: its nodes by glTF index, its mixer, its skeleton lines.
function stage(gltf, k) {
  const scene = new THREE.Scene();
  scene.add(new THREE.HemisphereLight(0xffffff, 0x30343a, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(1, 2, 1.5);
  scene.add(sun);
  const root = gltf.scene || new THREE.Group();
  scene.add(root);
  const nodes = new Map();
  let meshes = 0;
  root.traverse((o) => {
    const a = gltf.parser.associations.get(o);
    if (a && a.nodes !== undefined && !nodes.has(a.nodes)) nodes.set(a.nodes, o);
    if (o.isMesh) meshes++;
  });
  const materials = [];
  root.traverse((o) => {
    if (!o.isMesh) return;
    for (const m of Array.isArray(o.material) ? o.material : [o.material]) {
      materials.push({ m, transparent: m.transparent, opacity: m.opacity, depthWrite: m.depthWrite });
    }
  });
  const view = { k, scene, root, nodes, materials, clips: gltf.animations,
                 mixer: new THREE.AnimationMixer(root), action: null, skeleton: null, marker: null };
  if (meshes === 0) view.skeleton = skeletonOf(view);
  return view;
}

/// Lines from each node to its nearest node ancestor, for files without meshes.
function skeletonOf(view) {
  const pairs = [];
  const known = new Set(view.nodes.values());
  for (const o of known) {
    let p = o.parent;
    while (p && !known.has(p)) p = p.parent;
    if (p) pairs.push([p, o]);
  }
  const positions = new Float32Array(Math.max(pairs.length, 1) * 6);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute("position", new THREE.BufferAttribute(positions, 3));
  const color = view.k === 0 ? 0x4fb3ff : 0xffb347;
  const lines = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color }));
  const joints = new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ color, size: 8, sizeAttenuation: false }));
  const jointPositions = new Float32Array(Math.max(known.size, 1) * 3);
  joints.geometry.setAttribute("position", new THREE.BufferAttribute(jointPositions, 3));
  lines.frustumCulled = false;
  joints.frustumCulled = false;
  view.scene.add(lines, joints);
  const v = new THREE.Vector3();
  return {
    update() {
      pairs.forEach(([p, o], i) => {
        p.getWorldPosition(v); v.toArray(positions, i * 6);
        o.getWorldPosition(v); v.toArray(positions, i * 6 + 3);
      });
      [...known].forEach((o, i) => { o.getWorldPosition(v); v.toArray(jointPositions, i * 3); });
      geometry.attributes.position.needsUpdate = true;
      joints.geometry.attributes.position.needsUpdate = true;
    },
  };
}

// ---- clips and time --------------------------------------------------------------------

const views = [];
let clip = null; // data.clips entry
let duration = 0;

function clipOf(view, entry) {
  const byName = entry.name ? view.clips.find((c) => c.name === entry.name) : null;
  return byName || view.clips[entry.index] || null;
}

function chooseClip(i) {
  clip = data.clips[i] || null;
  state.clip = clip ? (clip.name || `animation ${clip.index}`) : null;
  duration = 0;
  for (const view of views) {
    view.mixer.stopAllAction();
    const c = clip ? clipOf(view, clip) : null;
    view.action = c ? view.mixer.clipAction(c) : null;
    if (view.action) {
      view.action.play();
      duration = Math.max(duration, c.duration);
    }
  }
  if (clip) {
    for (const s of Object.values(clip.series)) duration = Math.max(duration, s.t[s.t.length - 1] || 0);
  }
  state.duration = duration;
  $("scrub").max = String(duration || 1);
  state.selected = null;
  drawPlots();
  drawTable();
  seek(0);
}

function seek(t) {
  if (duration > 0) t = ((t % duration) + duration) % duration;
  else t = 0;
  state.time = t;
  for (const view of views) view.mixer.setTime(t);
  $("scrub").value = String(t);
  $("time").textContent = t.toFixed(3) + " s";
  for (const line of document.querySelectorAll(".cursor")) {
    const x = duration > 0 ? (t / duration) * 1000 : 0;
    line.setAttribute("x1", x);
    line.setAttribute("x2", x);
  }
  publish();
}

// ---- the error plots -------------------------------------------------------------------

function drawPlots() {
  const plots = $("plots");
  plots.replaceChildren();
  state.error_points = 0;
  state.max_error = {};
  if (!clip) return;
  const paths = Object.keys(clip.series).sort((x, y) => PATH_ORDER.indexOf(x) - PATH_ORDER.indexOf(y));
  if (paths.length === 0 && data.files.length > 1) plots.append(text("p", "No channel of this clip was compared.", "note"));
  const NS = "http://www.w3.org/2000/svg";
  for (const path of paths) {
    const s = clip.series[path];
    const max = s.e.reduce((m, e) => Math.max(m, e), 0);
    state.max_error[path] = max;
    const strip = document.createElement("div");
    strip.className = "strip";
    const title = document.createElement("div");
    title.className = "title";
    title.append(text("span", `${path} error (${s.units})`), text("span", "max " + num(max)));
    const worst = text("a", `worst at ${s.at.toFixed(3)} s`);
    worst.addEventListener("click", () => { state.playing = false; syncPlay(); seek(s.at); });
    title.append(worst);
    const svg = document.createElementNS(NS, "svg");
    svg.setAttribute("viewBox", "0 0 1000 100");
    svg.setAttribute("preserveAspectRatio", "none");
    svg.dataset.path = path;
    const line = document.createElementNS(NS, "polyline");
    const scaleY = max > 0 ? 92 / max : 0;
    const points = s.t.map((t, i) => `${duration > 0 ? (t / duration) * 1000 : 0},${96 - s.e[i] * scaleY}`);
    line.setAttribute("points", points.join(" "));
    line.setAttribute("fill", "none");
    line.setAttribute("stroke", "#ffb347");
    line.setAttribute("stroke-width", "1.5");
    line.setAttribute("vector-effect", "non-scaling-stroke");
    const cursor = document.createElementNS(NS, "line");
    cursor.setAttribute("class", "cursor");
    cursor.setAttribute("y1", "0");
    cursor.setAttribute("y2", "100");
    cursor.setAttribute("stroke", "#4fb3ff");
    cursor.setAttribute("vector-effect", "non-scaling-stroke");
    svg.append(line, cursor);
    svg.addEventListener("click", (e) => {
      const box = svg.getBoundingClientRect();
      seek(((e.clientX - box.left) / box.width) * duration);
    });
    state.error_points += line.points.numberOfItems;
    strip.append(title, svg);
    plots.append(strip);
  }
}

// ---- the channel table -----------------------------------------------------------------

function drawTable() {
  const host = $("channels");
  host.replaceChildren();
  $("unmatched").textContent = data.unmatched.length
    ? "Not compared: " + data.unmatched.join("; ") : "";
  if (!clip || clip.channels.length === 0) return;
  const rows = clip.channels.slice().sort((x, y) =>
    PATH_ORDER.indexOf(x.path) - PATH_ORDER.indexOf(y.path) || y.error.max - x.error.max);
  const table = document.createElement("table");
  const head = document.createElement("tr");
  for (const h of ["node", "path", "keys A → B", "B's interpolation", "max", "rms", "units", "worst at (s)"]) {
    head.append(text("th", h));
  }
  table.append(document.createElement("thead"));
  table.tHead.append(head);
  const body = document.createElement("tbody");
  for (const r of rows) {
    const tr = document.createElement("tr");
    tr.dataset.node = r.node;
    tr.dataset.path = r.path;
    const node = r.node === undefined ? r.pointer : r.node_name ? `${r.node} ${r.node_name}` : String(r.node);
    tr.append(text("td", node, "text"), text("td", r.path, "text"), text("td", `${r.keys_a} → ${r.keys_b}`),
              text("td", r.interpolation_b, "text"), text("td", num(r.error.max)), text("td", num(r.error.rms)),
              text("td", r.units, "text"), text("td", r.worst_at.toFixed(3)));
    tr.addEventListener("click", () => select(r, tr));
    body.append(tr);
  }
  table.append(body);
  host.append(text("h3", "Channels, largest error first"), table);
}

function select(row, tr) {
  for (const other of document.querySelectorAll("tbody tr.selected")) other.classList.remove("selected");
  tr.classList.add("selected");
  state.selected = { node: row.node, path: row.path, max: row.error.max, worst_at: row.worst_at };
  for (const view of views) mark(view, view.nodes.get(row.node));
  state.playing = false;
  syncPlay();
  seek(row.worst_at);
}

/// A marker on `object` in `view`'s scene, drawn over everything.
function mark(view, object) {
  if (view.marker) {
    view.marker.removeFromParent();
    view.marker = null;
  }
  if (!object) return;
  const group = new THREE.Group();
  const sphere = new THREE.Mesh(new THREE.SphereGeometry(radius * 0.025, 16, 12),
    new THREE.MeshBasicMaterial({ color: 0xff3366, depthTest: false }));
  const axes = new THREE.AxesHelper(radius * 0.12);
  axes.material.depthTest = false;
  sphere.renderOrder = axes.renderOrder = 999;
  group.add(sphere, axes);
  // Kept at the node's world position and rotation, whatever the node's scale.
  view.marker = group;
  view.markerTarget = object;
  view.scene.add(group);
}

// ---- rendering -------------------------------------------------------------------------

let renderer = null;
let camera = null;
let controls = null;
let radius = 1;

/// Frames the camera on where A and B go during the clip shown (their meshes and nodes at
/// 17 moments of it).
function frameCamera() {
  const box = new THREE.Box3();
  for (let i = 0; i <= 16; i++) {
    for (const view of views) {
      view.mixer.setTime((duration * i) / 16);
      view.root.updateMatrixWorld(true);
      box.expandByObject(view.root);
      for (const o of view.nodes.values()) box.expandByPoint(o.getWorldPosition(new THREE.Vector3()));
    }
  }
  if (box.isEmpty()) box.set(new THREE.Vector3(-1, -1, -1), new THREE.Vector3(1, 1, 1));
  const center = box.getCenter(new THREE.Vector3());
  radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 1e-3);
  camera = new THREE.PerspectiveCamera(40, 1, radius / 100, radius * 100);
  camera.position.set(center.x + radius * 0.9, center.y + radius * 0.6, center.z + radius * 2.4);
  camera.lookAt(center);
  if (renderer) {
    controls = new OrbitControls(camera, renderer.domElement);
    controls.target.copy(center);
    controls.update();
  }
}

function setGhost(view, ghost) {
  for (const { m, transparent, opacity, depthWrite } of view.materials) {
    m.transparent = ghost ? true : transparent;
    m.opacity = ghost ? 0.4 * opacity : opacity;
    m.depthWrite = ghost ? false : depthWrite;
    m.needsUpdate = true;
  }
}

const background = [new THREE.Color(0x0e1013), new THREE.Color(0x13110e)];

function draw() {
  for (const view of views) {
    view.root.updateMatrixWorld(true);
    if (view.skeleton) view.skeleton.update();
    if (view.marker) {
      view.markerTarget.getWorldPosition(view.marker.position);
      view.markerTarget.getWorldQuaternion(view.marker.quaternion);
    }
  }
  if (!renderer) return;
  const canvas = renderer.domElement;
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
    renderer.setSize(w, h, false);
  }
  const side = state.mode === "side" && views.length > 1;
  $("label-b").style.left = side ? "calc(50% + 8px)" : "8px";
  $("label-b").style.top = side ? "8px" : "34px";
  renderer.setScissorTest(true);
  renderer.autoClear = false;
  renderer.setClearColor(background[0]);
  renderer.clear();
  views.forEach((view, k) => {
    const x = side ? (k * w) / 2 : 0;
    const width = side ? w / 2 : w;
    renderer.setViewport(x, 0, width, h);
    renderer.setScissor(x, 0, width, h);
    camera.aspect = width / h;
    camera.updateProjectionMatrix();
    if (side) {
      renderer.setClearColor(background[k]);
      renderer.clear();
    } else if (k > 0) {
      renderer.clearDepth();
    }
    renderer.render(view.scene, camera);
  });
}

// ---- controls --------------------------------------------------------------------------

function syncPlay() {
  $("play").textContent = state.playing ? "Pause" : "Play";
}

function wire() {
  $("play").addEventListener("click", () => { state.playing = !state.playing; syncPlay(); });
  document.addEventListener("keydown", (e) => {
    if (e.code === "Space" && e.target.tagName !== "SELECT") { e.preventDefault(); $("play").click(); }
  });
  $("scrub").addEventListener("input", () => seek(Number($("scrub").value)));
  $("speed").addEventListener("change", () => { state.speed = Number($("speed").value); });
  $("mode").addEventListener("change", () => {
    state.mode = $("mode").value;
    if (views[1]) setGhost(views[1], state.mode === "overlay");
  });
  $("worst").addEventListener("click", () => {
    if (!clip) return;
    // The first path, in the table's order, that B changes at all.
    let best = null;
    for (const [path, s] of Object.entries(clip.series)) {
      if (s.max > 0 && (!best || PATH_ORDER.indexOf(path) < PATH_ORDER.indexOf(best.path))) best = { path, at: s.at };
    }
    if (best) { state.playing = false; syncPlay(); seek(best.at); }
  });
  const select = $("clip");
  data.clips.forEach((c, i) => {
    const option = text("option", c.name || `animation ${c.index}`);
    option.value = String(i);
    select.append(option);
  });
  select.addEventListener("change", () => chooseClip(Number(select.value)));
}

// ---- start -----------------------------------------------------------------------------

let lastStep = performance.now();
function step() {
  const now = performance.now();
  if (now - lastStep < 10) return;
  const dt = Math.min((now - lastStep) / 1000, 0.1);
  lastStep = now;
  if (state.playing && views.length) {
    state.played += dt * state.speed;
    seek(state.time + dt * state.speed);
  }
  try {
    draw();
  } catch (e) {
    fail("render", e);
  }
  publish();
}

async function start() {
  figures();
  wire();
  // Asked first, so that a browser without WebGL shows the tables with no error logged.
  const probe = document.createElement("canvas").getContext("webgl2");
  if (probe) {
    probe.getExtension("WEBGL_lose_context")?.loseContext();
    try {
      renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
      renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
      $("stage").prepend(renderer.domElement);
      state.webgl = true;
    } catch (e) {
      renderer = null;
    }
  }
  if (!renderer) {
    $("no-webgl").style.display = "block";
    $("stage").style.height = "auto";
    $("stage").style.minHeight = "0";
    for (const label of document.querySelectorAll("#stage .label")) label.style.display = "none";
  }
  const loaded = await Promise.all(files.map((f, k) => load(f).then(
    (gltf) => { state.loaded[k] = true; return gltf; },
    (e) => { fail(`decode ${data.files[k].name}`, e); return null; })));
  loaded.forEach((gltf, k) => { if (gltf) views.push(stage(gltf, k)); });
  chooseClip(0);
  frameCamera();
  // Each joint of a skeleton shows its rotation and scale by a small frame of axes.
  for (const view of views.filter((v) => v.skeleton)) {
    for (const o of view.nodes.values()) o.add(new THREE.AxesHelper(radius * 0.08));
  }
  seek(0);
  publish();
  // Animation frames where the page is shown; a timer too, for pages that get none.
  const frame = () => { step(); requestAnimationFrame(frame); };
  requestAnimationFrame(frame);
  setInterval(step, 50);
}

start().catch((e) => fail("start", e));

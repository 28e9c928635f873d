// Plays an original glTF and gltf-resample's output of it in three.js (GLTFLoader +
// AnimationMixer), samples every node of every clip at many times, and checks that the two
// differ by no more than the report says: the channel's `baking_error.max` for resampled
// channels, float noise for everything else.
//
//   node tests/interop/playback.mjs ORIGINAL OUTPUT REPORT.json [SAMPLES_PER_CLIP]
//
// Prints one JSON object: per clip and path the largest difference seen and the largest
// allowed; exits 1 if any difference is beyond what is allowed.
import { readFile } from "node:fs/promises";
import * as THREE from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";

// three's FileLoader reports progress with the browser's ProgressEvent while it fetches
// data-URI buffers; Node has Event but not ProgressEvent.
globalThis.ProgressEvent ??= class ProgressEvent extends Event {
  constructor(type, init = {}) {
    super(type);
    Object.assign(this, init);
  }
};

const [originalPath, outputPath, reportPath, samplesArg] = process.argv.slice(2);
if (!reportPath) {
  console.error("usage: playback.mjs ORIGINAL OUTPUT REPORT.json [SAMPLES_PER_CLIP]");
  process.exit(2);
}
const SAMPLES = Number(samplesArg ?? 300);

// Float noise: three stores and interpolates keyframes in float32.
const NOISE = { translation: 1e-5, rotation: 2e-4, scale: 1e-5, weights: 1e-5 };

/// Splits a GLB into its JSON and BIN chunks.
function splitGlb(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  let at = 12;
  let json = null;
  let bin = null;
  while (at + 8 <= view.byteLength) {
    const len = view.getUint32(at, true);
    const type = view.getUint32(at + 4, true);
    const data = bytes.subarray(at + 8, at + 8 + len);
    if (type === 0x4e4f534a) json = JSON.parse(new TextDecoder().decode(data));
    else if (type === 0x004e4942) bin = data;
    at += 8 + len;
  }
  return { json, bin };
}

function packGlb(json, bin) {
  const enc = new TextEncoder().encode(JSON.stringify(json));
  const jlen = Math.ceil(enc.length / 4) * 4;
  const blen = bin ? Math.ceil(bin.length / 4) * 4 : 0;
  const total = 12 + 8 + jlen + (bin ? 8 + blen : 0);
  const out = new Uint8Array(total);
  const v = new DataView(out.buffer);
  v.setUint32(0, 0x46546c67, true);
  v.setUint32(4, 2, true);
  v.setUint32(8, total, true);
  v.setUint32(12, jlen, true);
  v.setUint32(16, 0x4e4f534a, true);
  out.fill(0x20, 20, 20 + jlen);
  out.set(enc, 20);
  if (bin) {
    v.setUint32(20 + jlen, blen, true);
    v.setUint32(24 + jlen, 0x004e4942, true);
    out.set(bin, 28 + jlen);
  }
  return out.buffer;
}

/// Node has no image decoding: drop images, textures and materials (animation does not
/// depend on them), the same way for both files.
function withoutImages(json) {
  delete json.images;
  delete json.textures;
  delete json.samplers;
  delete json.materials;
  for (const mesh of json.meshes ?? []) for (const p of mesh.primitives) delete p.material;
  const imageExts = ["KHR_texture_basisu", "EXT_texture_webp", "EXT_texture_avif", "KHR_texture_transform"];
  for (const key of ["extensionsUsed", "extensionsRequired"]) {
    if (json[key]) json[key] = json[key].filter((e) => !imageExts.includes(e) && !e.startsWith("KHR_materials_"));
  }
  return json;
}

async function load(path) {
  const bytes = new Uint8Array(await readFile(path));
  const isGlb = new TextDecoder().decode(bytes.subarray(0, 4)) === "glTF";
  let data;
  if (isGlb) {
    const { json, bin } = splitGlb(bytes);
    data = packGlb(withoutImages(json), bin);
  } else {
    const json = withoutImages(JSON.parse(new TextDecoder().decode(bytes)));
    // Node's fetch cannot read relative files: inline external buffers as data URIs.
    for (const buffer of json.buffers ?? []) {
      if (buffer.uri && !buffer.uri.startsWith("data:")) {
        const file = await readFile(path.replace(/[^/]*$/, "") + decodeURIComponent(buffer.uri));
        buffer.uri = "data:application/octet-stream;base64," + file.toString("base64");
      }
    }
    data = JSON.stringify(json);
  }
  const gltf = await new Promise((resolve, reject) => new GLTFLoader().parse(data, "", resolve, reject));
  const nodes = await gltf.parser.getDependencies("node");
  return { gltf, nodes };
}

/// What each path of a node looks like at the current time.
function state(obj) {
  const meshes = obj.isMesh ? [obj] : obj.children.filter((c) => c.isMesh);
  const weights = meshes.flatMap((m) => Array.from(m.morphTargetInfluences ?? []));
  return {
    translation: obj.position.toArray(),
    rotation: obj.quaternion.toArray(),
    scale: obj.scale.toArray(),
    weights,
  };
}

function difference(path, a, b) {
  switch (path) {
    case "translation":
      return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
    case "rotation": {
      const na = Math.hypot(...a), nb = Math.hypot(...b);
      const d = a.reduce((s, x, i) => s + x * b[i], 0);
      const s = d < 0 ? -1 : 1;
      const chord = Math.hypot(...a.map((x, i) => x / na - (s * b[i]) / nb));
      return (4 * Math.asin(Math.min(1, chord / 2)) * 180) / Math.PI;
    }
    case "scale":
      return Math.max(...a.map((x, i) => (b[i] === 0 ? Math.abs(x - b[i]) : Math.abs(x - b[i]) / Math.abs(b[i]))));
    case "weights":
      return a.length ? Math.max(...a.map((x, i) => Math.abs(x - b[i]))) : 0;
  }
}

const report = JSON.parse(await readFile(reportPath, "utf8"));
const original = await load(originalPath);
const output = await load(outputPath);
const clips = [original.gltf.animations, output.gltf.animations];
if (clips[0].length !== clips[1].length) {
  console.log(JSON.stringify({ ok: false, error: "clip counts differ" }));
  process.exit(1);
}

// Allowed difference per (animation, node, path): the channel's baking error, else none.
const allowed = new Map();
for (const c of report.channels) allowed.set(`${c.animation}/${c.node}/${c.path}`, c.baking_error.max);

const results = [];
let ok = true;
for (let a = 0; a < clips[0].length; a++) {
  const players = [original, output].map((side, s) => {
    const mixer = new THREE.AnimationMixer(side.gltf.scene);
    const action = mixer.clipAction(clips[s][a]);
    action.setLoop(THREE.LoopOnce);
    action.clampWhenFinished = true;
    action.play();
    return mixer;
  });
  const duration = Math.max(clips[0][a].duration, clips[1][a].duration);
  const worst = {};
  for (let j = 0; j < SAMPLES; j++) {
    const t = (duration * j) / (SAMPLES - 1);
    players.forEach((m) => m.setTime(t));
    for (let n = 0; n < original.nodes.length; n++) {
      const [sa, sb] = [state(original.nodes[n]), state(output.nodes[n])];
      for (const path of ["translation", "rotation", "scale", "weights"]) {
        const d = difference(path, sb[path], sa[path]);
        const magnitude = path === "translation" ? 1 + Math.hypot(...sa.translation) : 1;
        const limit = (allowed.get(`${a}/${n}/${path}`) ?? 0) + NOISE[path] * magnitude;
        worst[path] ??= { max_difference: 0, max_ratio_to_allowed: 0, at: null };
        const w = worst[path];
        w.max_difference = Math.max(w.max_difference, d);
        if (d / limit > w.max_ratio_to_allowed) {
          w.max_ratio_to_allowed = d / limit;
          w.at = { time: t, node: n, difference: d, allowed: limit };
        }
        if (d > limit) ok = false;
      }
    }
  }
  results.push({ animation: a, name: clips[0][a].name, duration, paths: worst });
}
console.log(JSON.stringify({ ok, samples_per_clip: SAMPLES, clips: results }, null, 1));
process.exit(ok ? 0 : 1);

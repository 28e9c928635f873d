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
import { load } from "./load.mjs";

const [originalPath, outputPath, reportPath, samplesArg] = process.argv.slice(2);
if (!reportPath) {
  console.error("usage: playback.mjs ORIGINAL OUTPUT REPORT.json [SAMPLES_PER_CLIP]");
  process.exit(2);
}
const SAMPLES = Number(samplesArg ?? 300);

// Float noise: three stores and interpolates keyframes in float32.
const NOISE = { translation: 1e-5, rotation: 2e-4, scale: 1e-5, weights: 1e-5 };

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

// World-space error by three.js, independently of gltf-resample: both files played by
// three's AnimationMixer, each node's matrixWorld taken from three's scene graph, and the
// largest distance between the two at points SHELL from each node's origin along its axes
// (and the origin), over SAMPLES evenly spaced times of every clip and every key time.
//
//   node tests/interop/world.mjs A B SHELL [SAMPLES_PER_CLIP]
//
// Prints one JSON object: {"nodes": {INDEX: MAX, ...}, "max": MAX} over all clips.
import * as THREE from "three";
import { load } from "./load.mjs";

const [pathA, pathB, shellArg, samplesArg] = process.argv.slice(2);
if (!shellArg) {
  console.error("usage: world.mjs A B SHELL [SAMPLES_PER_CLIP]");
  process.exit(2);
}
const shell = Number(shellArg);
const SAMPLES = Number(samplesArg ?? 600);
const [a, b] = [await load(pathA), await load(pathB)];
const points = [new THREE.Vector3(), new THREE.Vector3(shell, 0, 0), new THREE.Vector3(0, shell, 0), new THREE.Vector3(0, 0, shell)];
const worst = {};
for (let c = 0; c < a.gltf.animations.length; c++) {
  const mixers = [a, b].map((side) => {
    const mixer = new THREE.AnimationMixer(side.gltf.scene);
    const action = mixer.clipAction(side.gltf.animations[c]);
    action.setLoop(THREE.LoopOnce);
    action.clampWhenFinished = true;
    action.play();
    return mixer;
  });
  const clip = a.gltf.animations[c];
  const duration = clip.duration;
  const times = [];
  for (let j = 0; j < SAMPLES; j++) times.push((duration * j) / (SAMPLES - 1));
  for (const track of clip.tracks) times.push(...track.times);
  // The nodes this clip moves: the animated ones and everything below them.
  const animated = new Set(clip.tracks.map((t) => t.name.split(".")[0]));
  const moved = a.nodes.map((node) => {
    for (let o = node; o; o = o.parent) if (animated.has(o.uuid) || animated.has(o.name)) return true;
    return false;
  });
  for (const t of times) {
    mixers.forEach((m) => m.setTime(Math.min(t, duration)));
    a.gltf.scene.updateMatrixWorld(true);
    b.gltf.scene.updateMatrixWorld(true);
    a.nodes.forEach((node, n) => {
      if (!moved[n]) return;
      let e = 0;
      for (const p of points) {
        const pa = p.clone().applyMatrix4(node.matrixWorld);
        const pb = p.clone().applyMatrix4(b.nodes[n].matrixWorld);
        e = Math.max(e, pa.distanceTo(pb));
      }
      worst[n] = Math.max(worst[n] ?? 0, e);
    });
  }
}
const max = Math.max(0, ...Object.values(worst));
console.log(JSON.stringify({ nodes: worst, max }));

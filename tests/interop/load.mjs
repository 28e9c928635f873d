// Loading glTF files into three.js under Node, for the interop checks: GLB framing, images
// dropped (Node decodes none; animation does not depend on them), external buffers inlined.
import { readFile } from "node:fs/promises";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";
// three.js's own decoder for EXT_meshopt_compression (WebAssembly), independent of ours.
import { MeshoptDecoder } from "three/examples/jsm/libs/meshopt_decoder.module.js";

// three's FileLoader reports progress with the browser's ProgressEvent while it fetches
// data-URI buffers; Node has Event but not ProgressEvent.
globalThis.ProgressEvent ??= class ProgressEvent extends Event {
  constructor(type, init = {}) {
    super(type);
    Object.assign(this, init);
  }
};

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

export async function load(path) {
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
  const gltf = await new Promise((resolve, reject) => new GLTFLoader().setMeshoptDecoder(MeshoptDecoder).parse(data, "", resolve, reject));
  const nodes = await gltf.parser.getDependencies("node");
  return { gltf, nodes };
}


// The glTF container, before three's GLTFLoader sees it: GLB or JSON glTF -> { json, bin },
// checked (cut files, broken JSON, external files, compression we have no decoder for), and
// rebuilt as one GLB holding only what a Rig needs. Materials, textures and images are dropped:
// the Rig has no use for them, and three decodes images with the DOM (Image, Blob URLs, `self`),
// which Node has not; so the loader runs the same way in the browser, the CLI and the server.

import { rigError } from './limits.js';

const GLB_MAGIC = 0x46546c67; // 'glTF'
const CHUNK_JSON = 0x4e4f534a;
const CHUNK_BIN = 0x004e4942;
// extensions that make the geometry unreadable without a decoder the rig reader does not load
// (GLTFLoader reads KHR_mesh_quantization itself: it is only integer attributes)
const UNDECODABLE = ['KHR_draco_mesh_compression', 'EXT_meshopt_compression'];

const pad4 = (n) => (n + 3) & ~3;

export function isGLB(u8) {
  return u8.length >= 4 && new DataView(u8.buffer, u8.byteOffset, 4).getUint32(0, true) === GLB_MAGIC;
}

function decodeDataUri(uri, damaged) {
  const comma = uri.indexOf(',');
  if (comma < 0 || !/;base64$/.test(uri.slice(0, comma))) throw damaged('a data: URI buffer that is not base64');
  let text;
  try {
    text = atob(uri.slice(comma + 1));
  } catch {
    throw damaged('a data: URI buffer that does not decode');
  }
  const out = new Uint8Array(text.length);
  for (let i = 0; i < text.length; i++) out[i] = text.charCodeAt(i);
  return out;
}

/** readContainer(u8, file) -> { json, bin: Uint8Array | null } with every buffer in bin. */
export function readContainer(u8, file) {
  const damaged = (why) => rigError('damaged', `is a damaged glTF (${why})`, file);
  let text,
    bin = null;
  if (isGLB(u8)) {
    if (u8.length < 20) throw damaged('the GLB header is cut off');
    const dv = new DataView(u8.buffer, u8.byteOffset, u8.byteLength);
    const version = dv.getUint32(4, true),
      length = dv.getUint32(8, true);
    if (version !== 2) throw rigError('unsupported', `is a glTF ${version} file (glTF 2.0 is supported)`, file);
    if (length > u8.length) throw damaged(`the file is ${u8.length} bytes, its header says ${length}: it is cut off`);
    const jsonLength = dv.getUint32(12, true);
    if (dv.getUint32(16, true) !== CHUNK_JSON || 20 + jsonLength > length) throw damaged('no JSON chunk');
    text = new TextDecoder().decode(u8.subarray(20, 20 + jsonLength));
    const at = 20 + pad4(jsonLength);
    if (at + 8 <= length && dv.getUint32(at + 4, true) === CHUNK_BIN) {
      const binLength = dv.getUint32(at, true);
      if (at + 8 + binLength > length) throw damaged('the binary chunk runs past the end of the file');
      bin = u8.subarray(at + 8, at + 8 + binLength);
    }
  } else {
    text = new TextDecoder().decode(u8);
  }
  let json;
  try {
    json = JSON.parse(text);
  } catch (e) {
    throw damaged(`its JSON does not parse: ${e.message}`);
  }
  if (!json || typeof json !== 'object' || !json.asset) throw damaged('no "asset" in its JSON');
  const major = parseInt(String(json.asset.version ?? ''), 10);
  const version = json.asset.version ?? '(no version)';
  if (!(major >= 2)) throw rigError('unsupported', `is a glTF ${version} file (glTF 2.0 is supported)`, file);
  const used = (json.extensionsRequired ?? []).concat(json.extensionsUsed ?? []);
  const blocked = UNDECODABLE.find((x) => used.includes(x));
  if (blocked) {
    const why = `uses ${blocked}, which the character reader cannot decode: export it uncompressed`;
    throw rigError('unsupported', why, file);
  }
  return { json, bin: mergeBuffers(json, bin, damaged, file) };
}

/** Every buffer (the GLB chunk, data: URIs) into one, the views moved along with them. */
function mergeBuffers(json, glbBin, damaged, file) {
  const buffers = json.buffers ?? [];
  const parts = buffers.map((b, i) => {
    if (b.uri === undefined) {
      if (i !== 0 || !glbBin) throw damaged(`buffer ${i} has no data`);
      return glbBin;
    }
    if (!String(b.uri).startsWith('data:')) {
      const why = `refers to the external file "${b.uri}": load a .glb, or a .gltf with embedded buffers`;
      throw rigError('unsupported', why, file);
    }
    return decodeDataUri(b.uri, damaged);
  });
  if (parts.length === 1 && !buffers[0].uri) return glbBin;
  const starts = [];
  let length = 0;
  for (const p of parts) {
    starts.push(length);
    length += pad4(p.length);
  }
  const out = new Uint8Array(length);
  parts.forEach((p, i) => out.set(p, starts[i]));
  for (const v of json.bufferViews ?? []) {
    if (!(v.buffer in starts)) throw damaged(`a buffer view refers to buffer ${v.buffer}, which is not there`);
    v.byteOffset = (v.byteOffset ?? 0) + starts[v.buffer];
    v.buffer = 0;
  }
  json.buffers = parts.length ? [{ byteLength: length }] : [];
  return parts.length ? out : null;
}

/** The JSON without what a Rig does not use (materials, textures, images, cameras, animations). */
export function forRig(json) {
  const out = { ...json };
  for (const key of ['materials', 'textures', 'images', 'samplers', 'cameras', 'animations']) delete out[key];
  const without = (object, key) => {
    const copy = { ...object };
    delete copy[key];
    return copy;
  };
  out.meshes = (json.meshes ?? []).map((m) => ({
    ...m,
    primitives: (m.primitives ?? []).map((p) => without(p, 'material')),
  }));
  const drop = ['KHR_materials_', 'KHR_texture_', 'EXT_texture_', 'KHR_lights_punctual', 'VRMC_', 'VRM'];
  const keep = (x) => !drop.some((d) => x.startsWith(d));
  if (json.extensionsUsed) out.extensionsUsed = json.extensionsUsed.filter(keep);
  if (json.extensionsRequired) out.extensionsRequired = json.extensionsRequired.filter(keep);
  if (json.extensions) out.extensions = Object.fromEntries(Object.entries(json.extensions).filter(([k]) => keep(k)));
  out.nodes = (json.nodes ?? []).map((n) => {
    const node = without(n, 'camera');
    if (node.extensions) node.extensions = Object.fromEntries(Object.entries(node.extensions).filter(([k]) => keep(k)));
    return node;
  });
  return out;
}

/** One GLB (ArrayBuffer) from JSON and its single binary buffer. */
export function toGLB(json, bin) {
  const text = new TextEncoder().encode(JSON.stringify(json));
  const jl = pad4(text.length),
    bl = bin ? pad4(bin.length) : 0;
  const out = new Uint8Array(20 + jl + (bin ? 8 + bl : 0));
  const dv = new DataView(out.buffer);
  dv.setUint32(0, GLB_MAGIC, true);
  dv.setUint32(4, 2, true);
  dv.setUint32(8, out.length, true);
  dv.setUint32(12, jl, true);
  dv.setUint32(16, CHUNK_JSON, true);
  out.fill(0x20, 20, 20 + jl); // the JSON chunk is padded with spaces
  out.set(text, 20);
  if (bin) {
    dv.setUint32(20 + jl, bl, true);
    dv.setUint32(24 + jl, CHUNK_BIN, true);
    out.set(bin, 28 + jl);
  }
  return out.buffer;
}

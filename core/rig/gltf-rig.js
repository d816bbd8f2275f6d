// glTF 2.0 (GLB or JSON with embedded buffers) -> Rig, with three's GLTFLoader. glTF is
// metres, Y up, +Z front by definition, so only the nodes' own transforms are baked in.
// The container and the vertex count are checked from the JSON before the loader decodes
// anything, so a damaged or oversized file fails fast with a clear message.

import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { LoadingManager } from 'three';
import { NO_SKELETON, RIG_LIMITS, rigError } from './limits.js';
import { rigFromScene } from './skin.js';

const GLB_MAGIC = 0x46546c67; // 'glTF'
const CHUNK_JSON = 0x4e4f534a;
const IDENTITY = [1, 0, 0, 0, 1, 0, 0, 0, 1];

export function isGLB(u8) {
  return u8.length >= 4 && new DataView(u8.buffer, u8.byteOffset, 4).getUint32(0, true) === GLB_MAGIC;
}

/** The JSON of a GLB or a .gltf, checked for what the loader would choke or hang on. */
function readJson(u8, file) {
  const damaged = (why) => rigError('damaged', `is a damaged glTF (${why})`, file);
  let text;
  if (isGLB(u8)) {
    if (u8.length < 20) throw damaged('the GLB header is cut off');
    const dv = new DataView(u8.buffer, u8.byteOffset, u8.byteLength);
    const version = dv.getUint32(4, true), length = dv.getUint32(8, true);
    if (version !== 2) throw rigError('unsupported', `is a glTF ${version} file (glTF 2.0 is supported)`, file);
    if (length > u8.length) throw damaged(`the file is ${u8.length} bytes, its header says ${length}: it is cut off`);
    const chunkLength = dv.getUint32(12, true);
    if (dv.getUint32(16, true) !== CHUNK_JSON || 20 + chunkLength > length) throw damaged('no JSON chunk');
    text = new TextDecoder().decode(u8.subarray(20, 20 + chunkLength));
  } else {
    text = new TextDecoder().decode(u8);
  }
  let json;
  try { json = JSON.parse(text); } catch (e) { throw damaged(`its JSON does not parse: ${e.message}`); }
  if (!json || typeof json !== 'object' || !json.asset) throw damaged('no "asset" in its JSON');
  for (const b of json.buffers ?? []) {
    if (b.uri !== undefined && !String(b.uri).startsWith('data:')) {
      const why = `refers to the external file "${b.uri}": load a .glb, or a .gltf with embedded buffers`;
      throw rigError('unsupported', why, file);
    }
  }
  return json;
}

/** Vertices of every mesh instance, from the accessor counts. */
function vertexCount(json) {
  let n = 0;
  for (const node of json.nodes ?? []) {
    const mesh = node.mesh !== undefined ? json.meshes?.[node.mesh] : null;
    for (const p of mesh?.primitives ?? []) n += json.accessors?.[p.attributes?.POSITION]?.count ?? 0;
  }
  return n;
}

function parse(u8, file) {
  const buffer = u8.byteOffset === 0 && u8.byteLength === u8.buffer.byteLength ? u8.buffer : u8.slice().buffer;
  const loader = new GLTFLoader(new LoadingManager());
  return new Promise((resolve, reject) => {
    try {
      const fail = (e) => reject(rigError('damaged', `could not be read as glTF (${e?.message ?? e})`, file));
      loader.parse(buffer, '', resolve, fail);
    } catch (e) {
      reject(rigError('damaged', `could not be read as glTF (${e.message})`, file));
    }
  });
}

/** Without a skin nothing marks joints: the largest tree of nodes that are not meshes, cameras or lights. */
function nodeTreeJoints(scene) {
  const plain = (o) => o !== scene && !o.isMesh && !o.isCamera && !o.isLight && !o.isSkinnedMesh;
  let best = null, bestSize = 0;
  for (const top of scene.children) {
    if (!plain(top)) continue;
    const members = new Set();
    const walk = (o) => { if (!plain(o)) return; members.add(o); o.children.forEach(walk); };
    walk(top);
    if (members.size > bestSize) { best = members; bestSize = members.size; }
  }
  return bestSize >= RIG_LIMITS.minTreeJoints ? best : null;
}

/** readGLTFRig(u8, { file, maxVertices }) -> { joints, mesh, warnings } */
export async function readGLTFRig(u8, { file = '', maxVertices = RIG_LIMITS.maxVertices } = {}) {
  const json = readJson(u8, file);
  const count = vertexCount(json);
  if (count > maxVertices) {
    throw rigError('too-many-vertices', `has ${count} vertices; the limit is ${maxVertices}: ` +
      'decimate the mesh (a retarget target needs a few thousand)', file);
  }
  if (!(json.nodes ?? []).length) throw rigError('no-skeleton', NO_SKELETON, file);
  const gltf = await parse(u8, file);
  const warnings = [];
  let isJoint = (o) => o.isBone === true;
  let hasBone = false;
  gltf.scene.traverse((o) => { hasBone ||= o.isBone === true; });
  if (!hasBone) {
    const tree = nodeTreeJoints(gltf.scene);
    if (!tree) throw rigError('no-skeleton', NO_SKELETON, file);
    isJoint = (o) => tree.has(o);
    warnings.push(`the file has no skin: its node tree of ${tree.size} nodes is taken as the skeleton`);
  }
  return rigFromScene(gltf.scene, {
    file, isJoint, nameOf: (o) => o.userData.name ?? o.name, axis: IDENTITY, unitMeters: 1, maxVertices, warnings,
  });
}

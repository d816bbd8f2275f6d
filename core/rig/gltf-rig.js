// glTF 2.0 (GLB or JSON with embedded buffers) -> Rig, with three's GLTFLoader. glTF is
// metres, Y up, +Z front by definition, so only the nodes' own transforms are baked in.
// The container and the vertex count are checked from the JSON before the loader decodes
// anything, so a damaged or oversized file fails fast with a clear message; the loader gets
// the geometry and nodes only (gltf-container.js).

import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { LoadingManager } from 'three';
import { forRig, readContainer, toGLB } from './gltf-container.js';
import { NO_SKELETON, RIG_LIMITS, rigError, tooManyVertices } from './limits.js';
import { rigFromScene } from './skin.js';

const IDENTITY = [1, 0, 0, 0, 1, 0, 0, 0, 1];

/** Vertices of every mesh instance, from the accessor counts. */
function vertexCount(json) {
  let n = 0;
  for (const node of json.nodes ?? []) {
    const mesh = node.mesh !== undefined ? json.meshes?.[node.mesh] : null;
    for (const p of mesh?.primitives ?? []) n += json.accessors?.[p.attributes?.POSITION]?.count ?? 0;
  }
  return n;
}

function parse(buffer, file) {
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
  let best = null,
    bestSize = 0;
  for (const top of scene.children) {
    if (!plain(top)) continue;
    const members = new Set();
    const walk = (o) => {
      if (!plain(o)) return;
      members.add(o);
      o.children.forEach(walk);
    };
    walk(top);
    if (members.size > bestSize) {
      best = members;
      bestSize = members.size;
    }
  }
  return bestSize >= RIG_LIMITS.minTreeJoints ? best : null;
}

/** readGLTFRig(u8, { file, maxVertices }) -> { joints, mesh, warnings } */
export async function readGLTFRig(u8, { file = '', maxVertices = RIG_LIMITS.maxVertices } = {}) {
  const { json, bin } = readContainer(u8, file);
  const count = vertexCount(json);
  if (count > maxVertices) throw tooManyVertices(file, count, maxVertices);
  if (!(json.nodes ?? []).length) throw rigError('no-skeleton', NO_SKELETON, file);
  const gltf = await parse(toGLB(forRig(json), bin), file);
  if (!gltf.scene) throw rigError('no-skeleton', NO_SKELETON, file); // nodes, but no scene shows them
  const warnings = [];
  let isJoint = (o) => o.isBone === true;
  let hasBone = false;
  gltf.scene.traverse((o) => {
    hasBone ||= o.isBone === true;
  });
  if (!hasBone) {
    const tree = nodeTreeJoints(gltf.scene);
    if (!tree) throw rigError('no-skeleton', NO_SKELETON, file);
    isJoint = (o) => tree.has(o);
    warnings.push(`the file has no skin: its node tree of ${tree.size} nodes is taken as the skeleton`);
  }
  return rigFromScene(gltf.scene, {
    file,
    isJoint,
    nameOf: (o) => o.userData.name ?? o.name,
    axis: IDENTITY,
    unitMeters: 1,
    maxVertices,
    warnings,
  });
}

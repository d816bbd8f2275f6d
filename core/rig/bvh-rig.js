// BVH -> Rig (joints only, no mesh). The rest pose is the FIRST motion frame, not the offsets:
// a BVH made from a character usually starts in that character's bind pose (T or A), while its
// offsets may describe any pose. BVH joints are world-aligned, so restWorld rotations are the
// first frame's accumulated channel rotations. Units are detected from the skeleton's size.

import { parseBVH } from '../formats/bvh.js';
import { forwardKinematicsOfFrame, jointLocalTransform } from '../scene/fk.js';
import { Matrix4, Quaternion } from 'three';
import { NO_SKELETON, rigError } from './limits.js';

/** Row-major 3x3 rotation -> [x, y, z, w]. */
function quaternionOf(R) {
  const m = new Matrix4().set(R[0], R[1], R[2], 0, R[3], R[4], R[5], 0, R[6], R[7], R[8], 0, 0, 0, 0, 1);
  return new Quaternion()
    .setFromRotationMatrix(m)
    .toArray()
    .map((v) => Math.round(v * 1e12) / 1e12 || 0);
}

const metres = (v, s) => Math.round(v * s * 1e9) / 1e9 || 0;

/** readBVHRig(u8, { file }) -> { joints, mesh: null, warnings } */
export function readBVHRig(u8, { file = '' } = {}) {
  if (u8.indexOf(0) !== -1) throw rigError('damaged', 'is not a text BVH file (binary data found)', file);
  let character;
  try {
    character = parseBVH(new TextDecoder('utf-8').decode(u8), { file, keepRestFrame: true });
  } catch (e) {
    throw rigError('damaged', `is a damaged BVH (${e.line ? `line ${e.line}: ` : ''}${e.reason ?? e.message})`, file);
  }
  const { joints: src, unitMeters: s, channelCount } = character;
  if (!src.length) throw rigError('no-skeleton', NO_SKELETON, file);
  const frame = character.motion.subarray(0, channelCount);
  const worldR = new Float64Array(9 * src.length);
  const worldP = forwardKinematicsOfFrame(src, frame, undefined, worldR);
  const joints = src.map((j, i) => {
    const { R, t } = jointLocalTransform(j, frame);
    return {
      name: j.name,
      parent: j.parent,
      isEndSite: j.isEndSite,
      restLocal: { position: [0, 1, 2].map((a) => metres(t[a], s)), quaternion: quaternionOf(R), scale: [1, 1, 1] },
      restWorld: {
        position: [0, 1, 2].map((a) => metres(worldP[3 * i + a], s)),
        quaternion: quaternionOf(worldR.subarray(9 * i, 9 * i + 9)),
      },
    };
  });
  return { joints, mesh: null, warnings: [] };
}

// Forward kinematics of a scene Character: world joint positions from its channels.
// world_j = world_parent * T(offset_j + position channels) * R_j, R_j the product of the
// joint's rotation channels in file order (BVH semantics; see README.md).

import { axisRotation, identity3, mul3 } from './rotation.js';

// Scratch of jointLocalTransform: it runs per joint per frame (millions of times for a long take),
// where two fresh arrays per call made forward kinematics mostly allocation and garbage collection.
const TMP = new Float64Array(9),
  ACC = new Float64Array(9);

/** Local rotation (row-major 3x3) and translation of joint j in one frame of channel values. */
export function jointLocalTransform(joint, frameValues, R = new Float64Array(9), t = new Float64Array(3)) {
  identity3(R);
  t[0] = joint.offset[0];
  t[1] = joint.offset[1];
  t[2] = joint.offset[2];
  const tmp = TMP,
    acc = ACC;
  for (let k = 0; k < joint.channels.length; k++) {
    const c = joint.channels[k];
    const v = frameValues[joint.channelOffset + k];
    if (c[1] === 'p') {
      t[c.charCodeAt(0) - 88] += v;
      continue;
    } // Xposition..Zposition
    axisRotation(c[0], v, tmp);
    mul3(R, tmp, acc);
    R.set(acc);
  }
  return { R, t };
}

/**
 * World positions (file units) of every joint in frame f, as Float64Array(3 * joints).
 * Also fills worldR (9 per joint) when given, for rotation fitting and export.
 */
export function forwardKinematics(character, f, out = new Float64Array(3 * character.joints.length), worldR = null) {
  const { joints, channelCount } = character;
  const frame = character.motion.subarray(f * channelCount, (f + 1) * channelCount);
  return forwardKinematicsOfFrame(joints, frame, out, worldR);
}

/** The same for one explicit frame of channel values (e.g. a rest frame). */
export function forwardKinematicsOfFrame(joints, frame, out = new Float64Array(3 * joints.length), worldR = null) {
  const Rw = worldR ?? new Float64Array(9 * joints.length);
  const R = new Float64Array(9),
    t = new Float64Array(3),
    tmp = new Float64Array(9);
  for (let j = 0; j < joints.length; j++) {
    const joint = joints[j];
    jointLocalTransform(joint, frame, R, t);
    const p = joint.parent;
    if (p < 0) {
      Rw.set(R, 9 * j);
      out[3 * j] = t[0];
      out[3 * j + 1] = t[1];
      out[3 * j + 2] = t[2];
      continue;
    }
    const Rp = Rw.subarray(9 * p, 9 * p + 9);
    for (let r = 0; r < 3; r++) {
      out[3 * j + r] = out[3 * p + r] + Rp[3 * r] * t[0] + Rp[3 * r + 1] * t[1] + Rp[3 * r + 2] * t[2];
    }
    mul3(Rp, R, tmp);
    Rw.set(tmp, 9 * j);
  }
  return out;
}

/** All frames' world positions in metres: Float64Array(frameCount * joints * 3). */
export function characterPositionsMeters(character) {
  const J = character.joints.length;
  const out = new Float64Array(character.frameCount * J * 3);
  const frame = new Float64Array(3 * J);
  const worldR = new Float64Array(9 * J);
  const s = character.unitMeters;
  for (let f = 0; f < character.frameCount; f++) {
    forwardKinematics(character, f, frame, worldR);
    for (let k = 0; k < 3 * J; k++) out[f * 3 * J + k] = frame[k] * s;
  }
  return out;
}

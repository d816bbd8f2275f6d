// Forward kinematics of a scene Character: world joint positions from its channels.
// world_j = world_parent * T(offset_j + position channels) * R_j, R_j the product of the
// joint's rotation channels in file order (BVH semantics; see README.md).

import { identity3 } from './rotation.js';

const DEG = Math.PI / 180;
// forwardKinematicsOfFrame's scratch (it runs once per frame: one joint's local transform at a time)
const SCRATCH_R = new Float64Array(9),
  SCRATCH_T = new Float64Array(3);

/**
 * R = R * (rotation about axis a of deg degrees), in place: only two columns change. The same
 * products and sums, in the same order, as mul3(R, axisRotation(a, deg)) without its zero terms
 * (x + 0 is x), so the result is the same to the bit, at a third of the work: this runs per
 * rotation channel per joint per frame, tens of millions of times for a long take.
 */
function rotateColumns(R, a, deg) {
  const ang = deg * DEG,
    c = Math.cos(ang),
    s = Math.sin(ang);
  // the two columns (i, j) the axis turns: X turns (1, 2), Y (2, 0) as in axisRotation's out[2] = s, Z (0, 1)
  const i = a === 'X' ? 1 : a === 'Y' ? 0 : 0,
    j = a === 'X' ? 2 : a === 'Y' ? 2 : 1;
  for (let r = 0; r < 9; r += 3) {
    const u = R[r + i],
      w = R[r + j];
    if (a === 'Y') {
      // Ry = [[c, 0, s], [0, 1, 0], [-s, 0, c]]: col0 = u c + w (-s), col2 = u s + w c
      R[r + i] = u * c + w * -s;
      R[r + j] = u * s + w * c;
    } else {
      // Rx = [[1, 0, 0], [0, c, -s], [0, s, c]], Rz = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
      R[r + i] = u * c + w * s;
      R[r + j] = u * -s + w * c;
    }
  }
}

/** Local rotation (row-major 3x3) and translation of joint j in one frame of channel values. */
export function jointLocalTransform(joint, frameValues, R = new Float64Array(9), t = new Float64Array(3)) {
  identity3(R);
  t[0] = joint.offset[0];
  t[1] = joint.offset[1];
  t[2] = joint.offset[2];
  for (let k = 0; k < joint.channels.length; k++) {
    const c = joint.channels[k];
    const v = frameValues[joint.channelOffset + k];
    if (c[1] === 'p') {
      t[c.charCodeAt(0) - 88] += v;
      continue;
    } // Xposition..Zposition
    rotateColumns(R, c[0], v);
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
  const R = SCRATCH_R,
    t = SCRATCH_T;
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
    // Rw_j = Rw_p * R: mul3's products and sums in its order, by offset (a subarray per joint
    // and frame was most of a long take's forward kinematics)
    const P = 9 * p,
      J = 9 * j;
    for (let r = 0; r < 3; r++) {
      out[3 * j + r] = out[3 * p + r] + Rw[P + 3 * r] * t[0] + Rw[P + 3 * r + 1] * t[1] + Rw[P + 3 * r + 2] * t[2];
    }
    for (let r = 0; r < 3; r++) {
      for (let c = 0; c < 3; c++) {
        Rw[J + r * 3 + c] = Rw[P + r * 3] * R[c] + Rw[P + r * 3 + 1] * R[3 + c] + Rw[P + r * 3 + 2] * R[6 + c];
      }
    }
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

// Solved vertex positions -> joint rotations of the scaled skeleton, for export (BVH, glTF).
// Each joint's world rotation is its reference world rotation turned by the rotation that best
// maps the reference directions to its (effective) children onto the solved ones: the shortest
// swing for one child, a least-squares fit (Kabsch/Horn) for several. Root translation comes
// from the solved root. Offsets of the scaled skeleton are the reference offsets times the
// bone's scale. Units: the character's file units on the way out.

import { quatToMatrix } from '../rig/rig.js';
import { forwardKinematics } from '../scene/fk.js';
import { matrixToEuler, mul3 } from '../scene/rotation.js';
import { coincidentOffsetTest } from '../scene/vertices.js';

const IDENTITY = Float64Array.of(1, 0, 0, 0, 1, 0, 0, 0, 1);
const transpose3 = (m) => Float64Array.of(m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]);

/** Rotation (row-major 3x3) taking unit vector a onto unit vector b by the shortest arc. */
export function swingRotation(a, b) {
  const c = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const v = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  if (c < -1 + 1e-12) {
    // opposite: turn half way round any axis perpendicular to a
    const p = Math.abs(a[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
    const ax = [a[1] * p[2] - a[2] * p[1], a[2] * p[0] - a[0] * p[2], a[0] * p[1] - a[1] * p[0]];
    const n = Math.hypot(...ax);
    const [x, y, z] = ax.map((q) => q / n);
    return Float64Array.of(
      2 * x * x - 1,
      2 * x * y,
      2 * x * z,
      2 * x * y,
      2 * y * y - 1,
      2 * y * z,
      2 * x * z,
      2 * y * z,
      2 * z * z - 1,
    );
  }
  const k = 1 / (1 + c);
  return Float64Array.of(
    c + k * v[0] * v[0],
    k * v[0] * v[1] - v[2],
    k * v[0] * v[2] + v[1],
    k * v[1] * v[0] + v[2],
    c + k * v[1] * v[1],
    k * v[1] * v[2] - v[0],
    k * v[2] * v[0] - v[1],
    k * v[2] * v[1] + v[0],
    c + k * v[2] * v[2],
  );
}

/** Least-squares rotation R minimising sum |R a_i - b_i|^2 (Horn's quaternion method). */
export function fitRotation(as, bs) {
  const S = new Float64Array(9);
  as.forEach((a, i) => {
    const b = bs[i];
    for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) S[3 * r + c] += a[r] * b[c];
  });
  const [xx, xy, xz, yx, yy, yz, zx, zy, zz] = S;
  const N = [
    [xx + yy + zz, yz - zy, zx - xz, xy - yx],
    [yz - zy, xx - yy - zz, xy + yx, zx + xz],
    [zx - xz, xy + yx, -xx + yy - zz, yz + zy],
    [xy - yx, zx + xz, yz + zy, -xx - yy + zz],
  ];
  // largest eigenvector by power iteration on N + shift I (shift keeps it positive)
  const shift =
    Math.abs(xx) +
    Math.abs(yy) +
    Math.abs(zz) +
    Math.abs(xy) +
    Math.abs(xz) +
    Math.abs(yx) +
    Math.abs(yz) +
    Math.abs(zx) +
    Math.abs(zy) +
    1e-12;
  // scalars, no arrays per step: an export runs this per joint per frame, up to 200 steps each
  // (the same operations in the same order as n = (N + shift I) q, q = n / |n|)
  let w = 1,
    x = 0,
    y = 0,
    z = 0;
  const row = (r) => 0 + N[r][0] * w + N[r][1] * x + N[r][2] * y + N[r][3] * z;
  for (let it = 0; it < 200; it++) {
    const n0 = row(0) + shift * w,
      n1 = row(1) + shift * x,
      n2 = row(2) + shift * y,
      n3 = row(3) + shift * z;
    const len = Math.hypot(n0, n1, n2, n3);
    const q0 = n0 / len,
      q1 = n1 / len,
      q2 = n2 / len,
      q3 = n3 / len;
    const d = Math.abs(q0 - w) + Math.abs(q1 - x) + Math.abs(q2 - y) + Math.abs(q3 - z);
    w = q0;
    x = q1;
    y = q2;
    z = q3;
    if (d < 1e-15) break;
  }
  return quatToMatrix([x, y, z, w]); // Horn's order is w first, rig.js takes [x, y, z, w]
}

const unit = (v) => {
  const n = Math.hypot(...v);
  return n > 1e-12 ? v.map((x) => x / n) : null;
};

/** Children reached through zero-length offsets: the joints that give a joint its direction. */
function effectiveChildren(joints, coincident) {
  const kids = joints.map(() => []);
  joints.forEach((j, i) => {
    if (j.parent >= 0) kids[j.parent].push(i);
  });
  const eff = joints.map(() => []);
  const walk = (root, j) => {
    for (const c of kids[j]) {
      if (coincident(joints[c].offset)) walk(root, c);
      else eff[root].push(c);
    }
  };
  joints.forEach((_, i) => walk(i, i));
  return eff;
}

/**
 * fitCharacterMotion(character, jointScale, solvedJointPositions, frames) -> Character with the
 * scaled skeleton and new motion channels. solvedJointPositions(f) gives Float64Array(3*J) in
 * metres; jointScale[j] scales joint j's offset; refFrameOf(f) is the reference frame whose
 * rotations seed solved frame f (solved frames may be resampled).
 */
export function fitCharacterMotion(character, jointScale, solvedJointPositions, frames, refFrameOf = (f) => f) {
  const { joints, channelCount } = character;
  const J = joints.length,
    s = character.unitMeters;
  const eff = effectiveChildren(joints, coincidentOffsetTest(character));
  const out = {
    ...character,
    joints: joints.map((j, i) => ({ ...j, offset: j.offset.map((x) => x * jointScale[i]), channels: [...j.channels] })),
    frameCount: frames,
    motion: new Float64Array(frames * channelCount),
    restFrame: character.restFrame ? character.restFrame.slice() : null,
  };
  const refPos = new Float64Array(3 * J),
    refR = new Float64Array(9 * J);
  const worldR = new Float64Array(9 * J);
  // per joint, once: its rotation channels' axis order ("ZYX")
  const orders = joints.map((joint) =>
    joint.channels
      .filter((c) => c.endsWith('rotation'))
      .map((c) => c[0])
      .join(''),
  );
  for (let f = 0; f < frames; f++) {
    const refFrame = Math.min(Math.round(refFrameOf(f)), character.frameCount - 1);
    forwardKinematics(character, refFrame, refPos, refR);
    const p = solvedJointPositions(f);
    const row = out.motion.subarray(f * channelCount, (f + 1) * channelCount);
    for (let j = 0; j < J; j++) {
      const joint = joints[j];
      const Rref = refR.subarray(9 * j, 9 * j + 9);
      let W = Rref;
      const as = [],
        bs = [];
      for (const c of eff[j]) {
        const a = unit([
          refPos[3 * c] - refPos[3 * j],
          refPos[3 * c + 1] - refPos[3 * j + 1],
          refPos[3 * c + 2] - refPos[3 * j + 2],
        ]);
        const b = unit([p[3 * c] - p[3 * j], p[3 * c + 1] - p[3 * j + 1], p[3 * c + 2] - p[3 * j + 2]]);
        if (a && b) {
          as.push(a);
          bs.push(b);
        }
      }
      if (as.length === 1) W = mul3(swingRotation(as[0], bs[0]), Rref);
      else if (as.length > 1) W = mul3(fitRotation(as, bs), Rref);
      worldR.set(W, 9 * j);
      if (joint.isEndSite) continue;
      const parentR = joint.parent >= 0 ? worldR.subarray(9 * joint.parent, 9 * joint.parent + 9) : IDENTITY;
      const local = mul3(transpose3(parentR), W);
      const order = orders[j];
      const angles = order.length === 3 ? matrixToEuler(local, order) : [];
      let r = 0;
      joint.channels.forEach((c, k) => {
        if (c.endsWith('rotation')) {
          row[joint.channelOffset + k] = angles[r++] ?? 0;
          return;
        }
        // position channels: the root's solved position (file units) minus its offset
        const axis = c.charCodeAt(0) - 88;
        if (joint.parent < 0) row[joint.channelOffset + k] = p[3 * j + axis] / s - out.joints[j].offset[axis];
        else
          row[joint.channelOffset + k] =
            character.motion[refFrame * channelCount + joint.channelOffset + k] * jointScale[j];
      });
    }
  }
  return out;
}

/** Largest distance (metres) between the solved joints and the FK of the fitted character. */
export function exportDeviation(fitted, solvedJointPositions) {
  const J = fitted.joints.length;
  const q = new Float64Array(3 * J);
  let worst = 0;
  for (let f = 0; f < fitted.frameCount; f++) {
    forwardKinematics(fitted, f, q);
    const p = solvedJointPositions(f);
    for (let j = 0; j < J; j++) {
      worst = Math.max(
        worst,
        Math.hypot(
          q[3 * j] * fitted.unitMeters - p[3 * j],
          q[3 * j + 1] * fitted.unitMeters - p[3 * j + 1],
          q[3 * j + 2] * fitted.unitMeters - p[3 * j + 2],
        ),
      );
    }
  }
  return worst;
}

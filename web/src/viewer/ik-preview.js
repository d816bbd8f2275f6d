// The pose shown while a joint is dragged, until the solve of the edit lands: the dragged joint
// on the pointer's point and its limb following with its bone lengths kept (two-bone IK of
// core/rig/limb-ik.js on joint, parent, grandparent: the elbow bends, the shoulder turns),
// everything below the joint carried along rigidly. Joints with no limb above them (the hips,
// a chain of stubs), or a target out of the limb's reach, move the joint's subtree the rest of
// the way. Pure: positions in, positions out (metres).
import { twoBoneIK } from '../../../core/rig/limb-ik.js';

const STUB_M = 0.005; // shorter bones (BVH "HipJoint" stubs) are skipped when finding the limb

const at = (P, j) => [P[3 * j], P[3 * j + 1], P[3 * j + 2]];
const dist = (P, a, b) => Math.hypot(P[3 * a] - P[3 * b], P[3 * a + 1] - P[3 * b + 1], P[3 * a + 2] - P[3 * b + 2]);

/** The nearest ancestor of j at least a stub away from it, or -1. */
function limbParent(parents, P, j) {
  let p = parents[j];
  while (p >= 0 && dist(P, p, j) < STUB_M) p = parents[p];
  return p;
}

/** Joints in the subtree of root (root included), by a walk of the parents array. */
function subtree(parents, root) {
  const inside = new Uint8Array(parents.length);
  inside[root] = 1;
  // parents come before children in every skeleton the readers make (BVH order)
  for (let j = 0; j < parents.length; j++) if (parents[j] >= 0 && inside[parents[j]]) inside[j] = 1;
  return inside;
}

function rotateAbout(P, inside, R, c, skip = -1) {
  for (let j = 0; j < inside.length; j++) {
    if (!inside[j] || j === skip) continue;
    const x = P[3 * j] - c[0],
      y = P[3 * j + 1] - c[1],
      z = P[3 * j + 2] - c[2];
    P[3 * j] = c[0] + R[0] * x + R[1] * y + R[2] * z;
    P[3 * j + 1] = c[1] + R[3] * x + R[4] * y + R[5] * z;
    P[3 * j + 2] = c[2] + R[6] * x + R[7] * y + R[8] * z;
  }
}

/**
 * previewPose(positions, parents, joint, target) -> Float64Array(J * 3): one frame's joint
 * positions with `joint` moved to target ([x, y, z]), its limb bent to reach it.
 */
export function previewPose(positions, parents, joint, target) {
  const P = Float64Array.from(positions);
  const mid = limbParent(parents, P, joint);
  const root = mid >= 0 ? limbParent(parents, P, mid) : -1;
  const ik = root >= 0 ? twoBoneIK(at(P, root), at(P, mid), at(P, joint), target, null) : null;
  if (ik) {
    const K = at(P, mid),
      H = at(P, root);
    rotateAbout(P, subtree(parents, mid), ik.bend, K, mid);
    rotateAbout(P, subtree(parents, root), ik.aim, H, root);
  }
  // what the limb does not reach (or all of it, with no limb): the joint's subtree moves on to
  // the target, so the dragged joint is always under the pointer (the solve then decides)
  const d = [0, 1, 2].map((k) => target[k] - P[3 * joint + k]);
  const inside = subtree(parents, joint);
  for (let j = 0; j < inside.length; j++) if (inside[j]) for (let k = 0; k < 3; k++) P[3 * j + k] += d[k];
  return P;
}

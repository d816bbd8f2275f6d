// Two-bone IK on the rig's legs and arms: the rig keeps its own bone lengths, so aiming each
// bone along the solved direction (pose.js) lets the solve's small length residuals add up down
// a chain (about 10 mm at the feet on CMU takes). Bending the knee (elbow) in its plane and
// turning the thigh (upper arm) puts the ankle (wrist) on the solved point whenever the rig's
// limb can reach it, so planted feet and hand contacts stay where the solver put them. The
// foot's (hand's) own world rotation is not changed.

import { axisAngleMatrix, mul3 } from '../scene/rotation.js';
import { swingRotation } from '../solver/fit-rotations.js';

const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const norm = (a) => Math.hypot(a[0], a[1], a[2]);
const unit = (a) => {
  const n = norm(a);
  return n > 1e-12 ? a.map((v) => v / n) : null;
};

/**
 * twoBoneIK(H, K, A, T, plane) -> { bend, aim } rotations (row-major) or null: `bend` turns the
 * lower segment about K so that |A' - H| = |T - H| (clamped to what the limb reaches), `aim`
 * then turns the whole limb about H onto T. H, K, A: hip (shoulder), knee (elbow), ankle (wrist)
 * of the rig; T the solved ankle; plane: a fallback bend normal when the limb is straight.
 */
export function twoBoneIK(H, K, A, T, plane) {
  const u = sub(H, K),
    v = sub(A, K);
  const a = norm(u),
    b = norm(v);
  if (a < 1e-9 || b < 1e-9) return null;
  const d = Math.min(a + b - 1e-9, Math.max(Math.abs(a - b) + 1e-9, norm(sub(T, H))));
  const want = Math.acos(Math.max(-1, Math.min(1, (a * a + b * b - d * d) / (2 * a * b))));
  const now = Math.acos(Math.max(-1, Math.min(1, dot(u, v) / (a * b))));
  const n = unit(cross(u, v)) ?? (plane ? unit(plane) : null);
  const bend = n ? axisAngleMatrix(n, want - now) : Float64Array.of(1, 0, 0, 0, 1, 0, 0, 0, 1);
  const v1 = [0, 1, 2].map((k) => bend[3 * k] * v[0] + bend[3 * k + 1] * v[1] + bend[3 * k + 2] * v[2]);
  const A1 = [K[0] + v1[0], K[1] + v1[1], K[2] + v1[2]];
  const from = unit(sub(A1, H)),
    to = unit(sub(T, H));
  if (!from || !to) return null;
  return { bend, aim: swingRotation(from, to) };
}

/** The world rotations of a limb's root and mid joints after twoBoneIK. */
export function applyLimbIK(W, root, mid, ik) {
  const Wr = W.subarray(9 * root, 9 * root + 9),
    Wm = W.subarray(9 * mid, 9 * mid + 9);
  const newRoot = mul3(ik.aim, Wr),
    newMid = mul3(mul3(ik.aim, ik.bend), Wm);
  W.set(newRoot, 9 * root);
  W.set(newMid, 9 * mid);
}

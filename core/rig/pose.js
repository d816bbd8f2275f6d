// Motion on the user's rig: per frame local rotations of every rig joint and the hips'
// translation, from the solved capture positions (or, for the naive baseline, from the
// capture's rotations alone). For each mapped rig joint:
//   rest alignment A: the rotation taking the capture's rest directions of the joint's bone(s)
//     onto the rig's (a T-pose capture onto an A-pose rig: the arms' A is 45 degrees), so the
//     rig takes the capture's posture, not its rest pose plus the capture's rotations;
//   W0 = D * A^T * Q, D the capture joint's world rotation at the frame relative to its rest
//     (the twist comes from here), Q the rig joint's rest world rotation: the naive copy;
//   solved: W = S * W0, S the rotation (shortest arc for one child, least squares for several)
//     that turns the predicted directions to the next mapped joints onto the solved capture
//     bones (solved joint to solved joint, as fit-rotations.js aims the capture's own bones).
// Unmapped rig joints (twist, roll, fingers, helpers, chain joints between mapped ends) keep
// their rest local transform: they follow their parent.

import { forwardKinematics } from '../scene/fk.js';
import { mul3 } from '../scene/rotation.js';
import { swingRotation, fitRotation } from '../solver/fit-rotations.js';
import { apply3, matrixToQuat, rigFromCharacter, rigRestPose, transpose3 } from './rig.js';
import { classifySkeleton } from './mapping.js';
import { applyLimbIK, twoBoneIK } from './limb-ik.js';
import { offPlaceAnchors, rigidPoints } from './shape.js';

// the limbs two-bone IK places on the solve: [root, mid, end] slots of the capture
const LIMBS = ['left', 'right'].flatMap((s) => [
  [`${s}Thigh`, `${s}Shin`, `${s}Foot`],
  [`${s}UpperArm`, `${s}Forearm`, `${s}Hand`],
]);

const I3 = Float64Array.of(1, 0, 0, 0, 1, 0, 0, 0, 1);
const unit = (v) => {
  const n = Math.hypot(...v);
  return n > 1e-12 ? v.map((x) => x / n) : null;
};
const sub = (P, i, Q, j) => [P[3 * i] - Q[3 * j], P[3 * i + 1] - Q[3 * j + 1], P[3 * i + 2] - Q[3 * j + 2]];

/**
 * The constant part of a character -> rig transfer: direction targets and rest alignments.
 * jointToVertex: the character's joint -> (global) solver vertex map.
 */
export function rigTransfer(character, rig, targetToSource, jointToVertex) {
  const J = rig.joints.length;
  const rest = rigRestPose(rig);
  const srcRest = rigRestPose(rigFromCharacter(character)).positions;
  const vOf = (t) => (targetToSource[t] >= 0 ? jointToVertex[targetToSource[t]] : -1);
  // direction targets: the mapped joints held at fixed offsets in the joint's frame, in other
  // vertices (rig/shape.js, the rigid shapes the solver's rig shape term gave the solve)
  const dirs = rigidPoints(rig, targetToSource, vOf, rest);
  // the rest alignment and the capture's turn (the naive copy) keep the bones they always had
  const alignDirs = rigidPoints(rig, targetToSource, vOf, rest, { offPlace: false });
  // a mapped joint off its vertex's place (a clavicle in the chest's vertex) aims from where the
  // rigid shape puts it, not from the vertex
  const anchors = offPlaceAnchors(rig, targetToSource, vOf, rest);
  const align = new Array(J);
  const hips = rig.joints.findIndex((_, t) => targetToSource[t] >= 0 && character.joints[targetToSource[t]].parent < 0);
  rig.joints.forEach((j, t) => {
    let p = j.parent;
    while (p >= 0 && targetToSource[p] < 0) p = rig.joints[p].parent;
    const inherited = p >= 0 ? align[p] : I3;
    if (targetToSource[t] < 0) {
      align[t] = inherited;
      return;
    }
    const as = [],
      bs = [];
    for (const c of alignDirs[t]) {
      const a = unit(sub(srcRest, targetToSource[c], srcRest, targetToSource[t]));
      const b = unit(sub(rest.positions, c, rest.positions, t));
      if (a && b) {
        as.push(a);
        bs.push(b);
      }
    }
    align[t] = as.length === 1 ? swingRotation(as[0], bs[0]) : as.length > 1 ? fitRotation(as, bs) : inherited;
  });
  const localRest = rig.joints.map((j, t) => {
    const R = rest.rotations.subarray(9 * t, 9 * t + 9);
    if (j.parent < 0) return { p: [...rest.positions.subarray(3 * t, 3 * t + 3)], R: Float64Array.from(R) };
    const Rp = transpose3(rest.rotations.subarray(9 * j.parent, 9 * j.parent + 9));
    return { p: apply3(Rp, sub(rest.positions, t, rest.positions, j.parent)), R: mul3(Rp, R) };
  });
  // the naive root motion scales with the hips' height over the feet (rest poses)
  const low = (P) => {
    let lo = Infinity;
    for (let i = 1; i < P.length; i += 3) lo = Math.min(lo, P[i]);
    return lo;
  };
  const srcHips = targetToSource[hips];
  const legRatio =
    (rest.positions[3 * hips + 1] - low(rest.positions)) / Math.max(1e-9, srcRest[3 * srcHips + 1] - low(srcRest));
  // rig joints of each limb (mapped from the capture's limb slots), root above mid above end
  let slots = {};
  try {
    slots = classifySkeleton(character.joints, srcRest, `the source ${character.name}`).slots;
  } catch {
    // a capture that is no humanoid by its own names and shape (a user mapping drives it): no limb IK
  }
  const rigJointOf = (slot) => (slots[slot] === undefined ? -1 : targetToSource.indexOf(slots[slot]));
  const above = (a, b) => {
    for (let x = rig.joints[b].parent; x >= 0; x = rig.joints[x].parent) if (x === a) return true;
    return false;
  };
  const limbs = LIMBS.map((l) => Object.assign(l.map(rigJointOf), { leg: l[2].endsWith('Foot') })).filter(
    ([r, m, e]) => r >= 0 && m >= 0 && e >= 0 && above(r, m) && above(m, e),
  );
  return {
    rig,
    character,
    targetToSource,
    jointToVertex,
    rest,
    srcRest,
    dirs,
    alignDirs,
    anchors,
    align,
    localRest,
    hips,
    legRatio,
    limbs,
  };
}

/**
 * The capture's world rotation for rig joint t at a frame, relative to the capture's rest
 * (BVH rest rotations are the identity): the rotation of the capture joint that carries the
 * bone to t's direction target (CMU's finger base, not the hand, turns the hand->finger bone),
 * turned so the capture's rest directions land exactly on its posed ones.
 */
function captureDelta(tr, t, srcPos, srcR) {
  const { targetToSource: t2s, character: ch, srcRest } = tr;
  const s = t2s[t],
    dirs = tr.alignDirs[t];
  const carrier = dirs.length === 1 ? ch.joints[t2s[dirs[0]]].parent : s;
  const D = srcR.subarray(9 * carrier, 9 * carrier + 9);
  if (!dirs.length) return D;
  const as = [],
    bs = [];
  for (const c of dirs) {
    const a = unit(apply3(D, sub(srcRest, t2s[c], srcRest, s)));
    const b = unit(sub(srcPos, t2s[c], srcPos, s));
    if (a && b) {
      as.push(a);
      bs.push(b);
    }
  }
  if (!as.length) return D;
  return mul3(as.length === 1 ? swingRotation(as[0], bs[0]) : fitRotation(as, bs), D);
}

/**
 * footLockAt(plants, solverFrameMap, frameMap = solverFrameMap) -> k -> the Set of solver vertices
 * planted at frame k of frameMap (rigMotion's footLock): plants are the solver's phases
 * ([vertex, first, last] in solver frames, solverFrameMap their scene frames); a frame of another
 * track (an export at the capture's rate) takes the plants of the solver frame nearest to it.
 */
export function footLockAt(plants = [], solverFrameMap, frameMap = solverFrameMap) {
  const F = solverFrameMap.length;
  const at = Array.from({ length: F }, () => new Set());
  for (const [vertex, first, last] of plants) for (let f = first; f <= last && f < F; f++) at[f].add(vertex);
  const nearest = (t) => {
    let lo = 0,
      hi = F - 1;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (solverFrameMap[mid] <= t) lo = mid;
      else hi = mid;
    }
    return Math.abs(solverFrameMap[hi] - t) < Math.abs(solverFrameMap[lo] - t) ? hi : lo;
  };
  const of = frameMap === solverFrameMap ? null : Int32Array.from(frameMap, nearest);
  return (k) => at[of ? of[k] : k] ?? new Set();
}

/**
 * rigMotion(transfer, { frames, refFrameOf, positions?, vertices, floorY, limbIK, footLock }) -> { frames,
 * quaternions: Float64Array(F*J*4) local [x,y,z,w], hipsLocal: Float64Array(F*3), world:
 * Float64Array(F*J*3) metres }. With positions (solved, F*V*3) the rig follows the solve (and
 * with limbIK its ankles and wrists land on the solved ones, limb-ik.js; off by default, so the
 * capture's own skeleton reproduces fit-rotations.js exactly: IK moves the solve's length
 * residuals from the feet into the knees). footLock (f -> Set of the solver vertices planted at
 * solver frame f, or null) puts the legs' ankles on the solved ones in every frame and, while a
 * toe is planted and its ankle is not, the toe instead (the ankle aimed so that the rig's own
 * foot ends on the solved toe): the rig's planted feet stand as still as the solve's. Without
 * them it is the naive copy: rotations from the capture, the hips' motion scaled by legRatio
 * about the floor.
 */
export function rigMotion(
  tr,
  { frames, refFrameOf = (f) => f, positions = null, vertices = 0, floorY = 0, limbIK = false, footLock = null },
) {
  const { rig, character: ch, targetToSource: t2s, jointToVertex: j2v } = tr;
  const J = rig.joints.length,
    S = ch.joints.length,
    u = ch.unitMeters;
  const quaternions = new Float64Array(frames * J * 4),
    hipsLocal = new Float64Array(frames * 3);
  const world = new Float64Array(frames * J * 3);
  const srcPos = new Float64Array(3 * S),
    srcR = new Float64Array(9 * S);
  const W = new Float64Array(9 * J),
    x = new Float64Array(3 * J);
  let hipsPos = null;
  // forward kinematics: mapped joints keep their world rotation, the others their rest local one
  const fk = () => {
    for (let t = 0; t < J; t++) {
      const p = rig.joints[t].parent,
        lr = tr.localRest[t];
      const Wp = p >= 0 ? W.subarray(9 * p, 9 * p + 9) : I3;
      const pos = t === tr.hips ? hipsPos : apply3(Wp, lr.p).map((v, k) => v + (p >= 0 ? x[3 * p + k] : 0));
      x.set(pos, 3 * t);
      if (t2s[t] < 0) W.set(mul3(Wp, lr.R), 9 * t);
    }
  };
  for (let f = 0; f < frames; f++) {
    const ref = Math.min(Math.round(refFrameOf(f)), ch.frameCount - 1);
    forwardKinematics(ch, ref, srcPos, srcR);
    const solved = (s) => {
      const o = (f * vertices + j2v[s]) * 3;
      return [positions[o], positions[o + 1], positions[o + 2]];
    };
    const s0 = t2s[tr.hips];
    const r = [srcPos[3 * s0] * u, srcPos[3 * s0 + 1] * u, srcPos[3 * s0 + 2] * u];
    hipsPos = positions ? solved(s0) : [r[0] * tr.legRatio, floorY + (r[1] - floorY) * tr.legRatio, r[2] * tr.legRatio];
    // parents before children: each mapped joint's place is known when its rotation is fitted
    for (let t = 0; t < J; t++) {
      const p = rig.joints[t].parent,
        lr = tr.localRest[t];
      const Wp = p >= 0 ? W.subarray(9 * p, 9 * p + 9) : I3;
      x.set(t === tr.hips ? hipsPos : apply3(Wp, lr.p).map((v, k) => v + (p >= 0 ? x[3 * p + k] : 0)), 3 * t);
      if (t2s[t] < 0) {
        W.set(mul3(Wp, lr.R), 9 * t);
        continue;
      }
      const Q = tr.rest.rotations.subarray(9 * t, 9 * t + 9);
      const D = captureDelta(tr, t, srcPos, srcR);
      const M = mul3(D, transpose3(tr.align[t]));
      let Wt = mul3(M, Q);
      if (positions && tr.dirs[t].length) {
        const as = [],
          bs = [];
        // solved to solved, as fit-rotations.js (the capture itself reproduces it); a joint off
        // its vertex's place from the vertex plus its offset from the joint there
        const a0 = tr.anchors[t];
        const from = a0 < 0 ? solved(t2s[t]) : solved(t2s[a0]).map((v, k) => v + x[3 * t + k] - x[3 * a0 + k]);
        for (const c of tr.dirs[t]) {
          const a = unit(apply3(M, sub(tr.rest.positions, c, tr.rest.positions, t)));
          const b = unit(solved(t2s[c]).map((v, k) => v - from[k]));
          if (a && b) {
            as.push(a);
            bs.push(b);
          }
        }
        if (as.length === 1) Wt = mul3(swingRotation(as[0], bs[0]), Wt);
        else if (as.length > 1) Wt = mul3(fitRotation(as, bs), Wt);
      }
      W.set(Wt, 9 * t);
    }
    if (positions && (limbIK || footLock)) {
      const planted = footLock ? footLock(f) : null;
      for (const limb of tr.limbs) {
        if (!limbIK && !limb.leg) continue;
        const [root, mid, end] = limb;
        const at = (t) => [x[3 * t], x[3 * t + 1], x[3 * t + 2]];
        const sH = solved(t2s[root]),
          sK = solved(t2s[mid]);
        let sA = solved(t2s[end]);
        // a planted toe whose ankle is not: the ankle where the rig's foot (its world rotation
        // stays) puts the toe on the solved one
        const toe = limb.leg && planted ? tr.dirs[end][0] : undefined;
        if (toe !== undefined && planted.has(j2v[t2s[toe]]) && !planted.has(j2v[t2s[end]])) {
          const sT = solved(t2s[toe]);
          sA = sT.map((v, k) => v - (x[3 * toe + k] - x[3 * end + k]));
        }
        const plane = [0, 1, 2].map(
          (k) =>
            [
              (sH[1] - sK[1]) * (sA[2] - sK[2]) - (sH[2] - sK[2]) * (sA[1] - sK[1]),
              (sH[2] - sK[2]) * (sA[0] - sK[0]) - (sH[0] - sK[0]) * (sA[2] - sK[2]),
              (sH[0] - sK[0]) * (sA[1] - sK[1]) - (sH[1] - sK[1]) * (sA[0] - sK[0]),
            ][k],
        );
        const ik = twoBoneIK(at(root), at(mid), at(end), sA, plane);
        if (ik) {
          applyLimbIK(W, root, mid, ik);
          fk();
        }
      }
    }
    for (let t = 0; t < J; t++) {
      const p = rig.joints[t].parent;
      const Wp = p >= 0 ? W.subarray(9 * p, 9 * p + 9) : I3;
      const q = matrixToQuat(mul3(transpose3(Wp), W.subarray(9 * t, 9 * t + 9))),
        o = (f * J + t) * 4;
      // the same hemisphere as the previous frame's, so keyframe interpolation takes the short way
      if (
        f > 0 &&
        q[0] * quaternions[o - 4 * J] +
          q[1] * quaternions[o - 4 * J + 1] +
          q[2] * quaternions[o - 4 * J + 2] +
          q[3] * quaternions[o - 4 * J + 3] <
          0
      )
        for (let k = 0; k < 4; k++) q[k] = -q[k];
      quaternions.set(q, o);
      if (t === tr.hips) {
        const xp = p >= 0 ? [x[3 * p], x[3 * p + 1], x[3 * p + 2]] : [0, 0, 0];
        hipsLocal.set(
          apply3(
            transpose3(Wp),
            hipsPos.map((v, k) => v - xp[k]),
          ),
          f * 3,
        );
      }
    }
    world.set(x, f * J * 3);
  }
  return { frames, quaternions, hipsLocal, world };
}

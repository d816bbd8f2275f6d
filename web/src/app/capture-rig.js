// A retargeted capture character (BVH semantics: offsets, channels) as a Rig with a mesh
// (core/rig/README.md) and its motion in rigClip's layout, so the glTF export of the capture
// skeleton goes through the same rig exporter as a user's target (core/rig/export-rig.js):
// joints named as in the input, rest pose = the BVH offsets (world-aligned joint frames),
// the capsules the view draws (capsule-figure.js radii) in one mesh, each capsule skinned
// rigidly (weight 1) to the bone's parent joint. No React here.
import * as THREE from 'three';
import { forwardKinematics, jointLocalTransform } from '../../../core/scene/fk.js';
import { matrixToQuat } from '../../../core/rig/rig.js';
import { boneRadius } from '../viewer/capsule-figure.js';

const MIN_BONE = 0.005; // metres: shorter bones (BVH "HipJoint" stubs) get no capsule, as in the view
const Y = new THREE.Vector3(0, 1, 0);

/** Rest world positions (metres, 3 per joint) of a BVH skeleton: its offsets added down the tree. */
function restWorld(joints, s) {
  const P = new Float64Array(3 * joints.length);
  joints.forEach((j, i) => {
    for (let k = 0; k < 3; k++) P[3 * i + k] = j.offset[k] * s + (j.parent >= 0 ? P[3 * j.parent + k] : 0);
  });
  return P;
}

/** The capsules, one per bone, in the rest pose, as one skinned mesh (Rig mesh layout). */
function capsuleMesh(joints, P) {
  const positions = [],
    normals = [],
    skinIndex = [],
    skinWeight = [],
    indices = [];
  const a = new THREE.Vector3(),
    b = new THREE.Vector3(),
    dir = new THREE.Vector3(),
    m = new THREE.Matrix4(),
    q = new THREE.Quaternion(),
    nm = new THREE.Matrix3(),
    v = new THREE.Vector3();
  joints.forEach((j, i) => {
    if (j.parent < 0) return;
    a.fromArray(P, 3 * j.parent);
    b.fromArray(P, 3 * i);
    const len = dir.subVectors(b, a).length();
    if (len < MIN_BONE) return;
    const g = new THREE.CapsuleGeometry(boneRadius(joints[j.parent].name), len, 4, 12);
    m.compose(a.clone().add(b).multiplyScalar(0.5), q.setFromUnitVectors(Y, dir.normalize()), v.set(1, 1, 1));
    nm.getNormalMatrix(m);
    const base = positions.length / 3;
    const gp = g.attributes.position,
      gn = g.attributes.normal;
    for (let k = 0; k < gp.count; k++) {
      positions.push(...v.fromBufferAttribute(gp, k).applyMatrix4(m).toArray());
      normals.push(...v.fromBufferAttribute(gn, k).applyMatrix3(nm).normalize().toArray());
      skinIndex.push(j.parent, 0, 0, 0);
      skinWeight.push(1, 0, 0, 0);
    }
    for (const k of g.index.array) indices.push(base + k);
    g.dispose();
  });
  // joint frames are world-aligned at rest: the inverse bind is a translation by -rest position
  const inverseBind = new Float64Array(16 * joints.length);
  joints.forEach((_, t) => {
    m.makeTranslation(-P[3 * t], -P[3 * t + 1], -P[3 * t + 2]).toArray(inverseBind, 16 * t);
  });
  return { positions, normals, skinIndex, skinWeight, indices, inverseBind };
}

/**
 * The local translation of every joint (3 per joint per frame, metres) that puts it on the
 * solver's joint, under the character's own rotations: t_j = R_parent^T (p_j - p_parent).
 */
function solvedTranslations(ch, solved) {
  const J = ch.joints.length,
    F = ch.frameCount;
  const out = new Float32Array(F * J * 3),
    W = new Float64Array(9 * J);
  for (let f = 0; f < F; f++) {
    forwardKinematics(ch, f, undefined, W);
    const p = solved(f);
    ch.joints.forEach((j, i) => {
      const o = (f * J + i) * 3,
        q = j.parent;
      if (q < 0) return out.set(p.subarray(3 * i, 3 * i + 3), o);
      const d = [0, 1, 2].map((k) => p[3 * i + k] - p[3 * q + k]);
      for (let k = 0; k < 3; k++) out[o + k] = W[9 * q + k] * d[0] + W[9 * q + 3 + k] * d[1] + W[9 * q + 6 + k] * d[2];
    });
  }
  return out;
}

/**
 * captureRig(ch, solved?) -> { rig, motion, hips, extraPositions }: ch a scene Character (the
 * retargeted one of core/solver/export-motion.js). motion: { frames, quaternions (4 per joint per
 * frame, the local rotation), hipsLocal (3 per frame, metres) } as rigClip reads them; hips the
 * first root's index; extraPositions: [{ joint, values }] for the other joints that move: with
 * solved (frame -> the solver's joints, 3 per joint, metres) every joint, onto the solve; without,
 * those with position channels.
 */
export function captureRig(ch, solved = null) {
  const s = ch.unitMeters,
    J = ch.joints.length,
    F = ch.frameCount,
    C = ch.channelCount;
  const P = restWorld(ch.joints, s);
  const rig = {
    name: ch.name,
    joints: ch.joints.map((j) => ({
      name: j.name,
      parent: j.parent,
      isEndSite: !!j.isEndSite,
      restLocal: { position: j.offset.map((x) => x * s), quaternion: [0, 0, 0, 1], scale: [1, 1, 1] },
    })),
    mesh: capsuleMesh(ch.joints, P),
  };
  const hips = ch.joints.findIndex((j) => j.parent < 0);
  const moving = ch.joints
    .map((j, i) => (j.channels.some((c) => c.endsWith('position')) ? i : -1))
    .filter((i) => i >= 0);
  const quaternions = new Float32Array(F * J * 4);
  const local = new Map(moving.map((i) => [i, new Float32Array(3 * F)]));
  const R = new Float64Array(9),
    t = new Float64Array(3);
  for (let f = 0; f < F; f++) {
    const values = ch.motion.subarray(f * C, (f + 1) * C);
    ch.joints.forEach((j, i) => {
      if (!j.channels.length) {
        quaternions[(f * J + i) * 4 + 3] = 1;
        return;
      }
      jointLocalTransform(j, values, R, t);
      const o = (f * J + i) * 4,
        qf = matrixToQuat(R);
      // the sign nearest the previous frame's, so players interpolating between keys turn the short way
      const prev = f ? quaternions.subarray(o - J * 4, o - J * 4 + 4) : null;
      const flip = prev && prev[0] * qf[0] + prev[1] * qf[1] + prev[2] * qf[2] + prev[3] * qf[3] < 0;
      quaternions.set(flip ? qf.map((x) => -x) : qf, o);
      const pos = local.get(i);
      if (pos) for (let k = 0; k < 3; k++) pos[3 * f + k] = t[k] * s;
    });
  }
  if (solved) {
    const T = solvedTranslations(ch, solved);
    ch.joints.forEach((_, i) => {
      const v = new Float32Array(3 * F);
      for (let f = 0; f < F; f++) v.set(T.subarray((f * J + i) * 3, (f * J + i) * 3 + 3), 3 * f);
      local.set(i, v);
    });
  }
  const hipsLocal = local.get(hips) ?? Float32Array.from({ length: 3 * F }, (_, k) => P[3 * hips + (k % 3)]);
  const extraPositions = [...local.keys()]
    .filter((i) => i !== hips)
    .sort((a, b) => a - b)
    .map((joint) => ({ joint, values: local.get(joint) }));
  return { rig, motion: { frames: F, quaternions, hipsLocal }, hips, extraPositions };
}

// The Rig object (README.md): a user's character skeleton in metres, Y up. Helpers every rig
// consumer shares: its rest pose as world positions and rotations, children lists, and a Rig
// made from a BVH Character (so another BVH skeleton, or the capture itself, can be a target).

import { forwardKinematicsOfFrame } from '../scene/fk.js';
import { mul3 } from '../scene/rotation.js';

/** Row-major 3x3 rotation of a unit quaternion [x, y, z, w]. */
export function quatToMatrix([x, y, z, w]) {
  return Float64Array.of(
    1 - 2 * (y * y + z * z),
    2 * (x * y - w * z),
    2 * (x * z + w * y),
    2 * (x * y + w * z),
    1 - 2 * (x * x + z * z),
    2 * (y * z - w * x),
    2 * (x * z - w * y),
    2 * (y * z + w * x),
    1 - 2 * (x * x + y * y),
  );
}

/** Unit quaternion [x, y, z, w] of a row-major rotation matrix (Shepperd's method). */
export function matrixToQuat(m) {
  const [a, b, c, d, e, f, g, h, i] = m;
  const tr = a + e + i;
  let q;
  if (tr > 0) {
    const s = 2 * Math.sqrt(tr + 1);
    q = [(h - f) / s, (c - g) / s, (d - b) / s, s / 4];
  } else if (a > e && a > i) {
    const s = 2 * Math.sqrt(1 + a - e - i);
    q = [s / 4, (b + d) / s, (c + g) / s, (h - f) / s];
  } else if (e > i) {
    const s = 2 * Math.sqrt(1 + e - a - i);
    q = [(b + d) / s, s / 4, (f + h) / s, (c - g) / s];
  } else {
    const s = 2 * Math.sqrt(1 + i - a - e);
    q = [(c + g) / s, (f + h) / s, s / 4, (d - b) / s];
  }
  const n = Math.hypot(...q);
  return q.map((x) => x / n);
}

export const transpose3 = (m) => Float64Array.of(m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]);
export const apply3 = (m, v) => [
  m[0] * v[0] + m[1] * v[1] + m[2] * v[2],
  m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
  m[6] * v[0] + m[7] * v[1] + m[8] * v[2],
];

// A rig's rest transform may come as { position|translation, quaternion|rotation } or as a
// column-major 4x4 matrix (glTF's layout); readers differ, consumers should not.
function transformParts(t) {
  if (!t) return null;
  if (Array.isArray(t) || ArrayBuffer.isView(t)) {
    if (t.length !== 16) return null;
    const R = Float64Array.of(t[0], t[4], t[8], t[1], t[5], t[9], t[2], t[6], t[10]);
    for (let c = 0; c < 3; c++) {
      // strip scale from each column
      const n = Math.hypot(R[c], R[3 + c], R[6 + c]) || 1;
      R[c] /= n;
      R[3 + c] /= n;
      R[6 + c] /= n;
    }
    return { p: [t[12], t[13], t[14]], R };
  }
  const p = t.position ?? t.translation ?? [0, 0, 0];
  const q = t.quaternion ?? t.rotation ?? [0, 0, 0, 1];
  return { p: [...p], R: quatToMatrix(q) };
}

/**
 * rigRestPose(rig) -> { positions: Float64Array(3J), rotations: Float64Array(9J) } in world space
 * (metres). restWorld is used when the reader gave it, else restLocal is composed down the tree.
 */
export function rigRestPose(rig) {
  const J = rig.joints.length;
  const positions = new Float64Array(3 * J),
    rotations = new Float64Array(9 * J);
  rig.joints.forEach((j, i) => {
    const w = transformParts(j.restWorld);
    if (w) {
      positions.set(w.p, 3 * i);
      rotations.set(w.R, 9 * i);
      return;
    }
    const l = transformParts(j.restLocal) ?? { p: [0, 0, 0], R: quatToMatrix([0, 0, 0, 1]) };
    if (j.parent < 0) {
      positions.set(l.p, 3 * i);
      rotations.set(l.R, 9 * i);
      return;
    }
    const Rp = rotations.subarray(9 * j.parent, 9 * j.parent + 9);
    const d = apply3(Rp, l.p);
    for (let k = 0; k < 3; k++) positions[3 * i + k] = positions[3 * j.parent + k] + d[k];
    rotations.set(mul3(Rp, l.R), 9 * i);
  });
  return { positions, rotations };
}

/** Children of every joint. */
export function childrenOf(joints) {
  const kids = joints.map(() => []);
  joints.forEach((j, i) => {
    if (j.parent >= 0) kids[j.parent].push(i);
  });
  return kids;
}

/** Depth of every joint (roots 0). Joints are listed parents first (README.md). */
export function depthsOf(joints) {
  const d = [];
  joints.forEach((j, i) => {
    d[i] = j.parent < 0 ? 0 : d[j.parent] + 1;
  });
  return d;
}

/** Throws unless the rig has a usable skeleton (the CLI names the file in the message). */
export function checkRig(rig) {
  if (!rig || !Array.isArray(rig.joints) || rig.joints.length === 0) throw new Error('it has no skeleton (no joints)');
  rig.joints.forEach((j, i) => {
    if (!(j.parent >= -1 && j.parent < i)) throw new Error(`joint ${i} '${j.name}' has a bad parent ${j.parent}`);
  });
}

/**
 * A Rig from a BVH scene Character: its rest pose is the skeleton with zero rotations (the
 * BVH convention), in metres. End Sites are kept as leaf joints so head top and toe tips map.
 */
export function rigFromCharacter(character, { name = character.name, file = character.source?.file } = {}) {
  const s = character.unitMeters;
  const zero = new Float64Array(character.channelCount);
  const world = forwardKinematicsOfFrame(character.joints, zero);
  const joints = character.joints.map((j, i) => ({
    name: j.name,
    parent: j.parent,
    restLocal: { position: j.offset.map((x) => x * s), quaternion: [0, 0, 0, 1] },
    restWorld: { position: [world[3 * i] * s, world[3 * i + 1] * s, world[3 * i + 2] * s], quaternion: [0, 0, 0, 1] },
    isEndSite: j.isEndSite,
  }));
  return { name, file, joints, mesh: null };
}

/**
 * A Rig from a table (tests, hand-made targets): rows [name, parentName | null, [x, y, z] world
 * rest position in metres], rest rotations identity unless a row has a 4th entry (quaternion).
 */
export function makeRig(name, rows) {
  const index = new Map(rows.map((r, i) => [r[0], i]));
  const joints = rows.map(([n, parent, p, q]) => ({
    name: n,
    parent: parent === null ? -1 : index.get(parent),
    restWorld: { position: [...p], quaternion: q ?? [0, 0, 0, 1] },
  }));
  joints.forEach((j, i) => {
    if (j.parent === undefined) throw new Error(`makeRig: ${rows[i][0]} has an unknown parent ${rows[i][1]}`);
    const Rp = j.parent < 0 ? quatToMatrix([0, 0, 0, 1]) : quatToMatrix(joints[j.parent].restWorld.quaternion);
    const pp = j.parent < 0 ? [0, 0, 0] : joints[j.parent].restWorld.position;
    const d = j.restWorld.position.map((x, k) => x - pp[k]);
    const Rl = mul3(transpose3(Rp), quatToMatrix(j.restWorld.quaternion));
    j.restLocal = { position: apply3(transpose3(Rp), d), quaternion: matrixToQuat(Rl) };
  });
  return { name, file: `${name}.table`, joints, mesh: null };
}

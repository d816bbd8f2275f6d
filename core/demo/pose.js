// Pose building: set joints' WORLD rotations (bone orientation relative to the T-pose), read
// world positions, and convert to BVH channel values (local ZYX Euler angles).
// Includes the analytic two-bone IK used for legs and arms.

import {
  IDENTITY,
  add,
  clamp,
  cross,
  dot,
  fromAxes,
  length,
  madd,
  matrixToEulerZYX,
  mulMM,
  mulMV,
  normalize,
  perpTo,
  scale,
  sub,
  transpose,
} from './vec.js';

export class Pose {
  constructor(skeleton) {
    this.sk = skeleton;
    this.rootPos = [0, 0, 0];
    this.W = new Array(skeleton.joints.length).fill(null); // world rotations that were set
  }
  i(name) {
    const j = this.sk.index.get(name);
    if (j === undefined) throw new Error(`no joint ${name}`);
    return j;
  }
  /** World rotation of a joint: its own if set, else inherited from its parent. */
  world(name) {
    return this.worldOf(typeof name === 'number' ? name : this.i(name));
  }
  worldOf(j) {
    for (let k = j; k >= 0; k = this.sk.joints[k].parent) if (this.W[k]) return this.W[k];
    return IDENTITY;
  }
  setWorld(name, R) {
    this.W[this.i(name)] = R;
    return R;
  }
  /** Sets a joint's rotation relative to its parent's world rotation. */
  setLocal(name, R) {
    const j = this.i(name);
    return (this.W[j] = mulMM(this.worldOf(this.sk.joints[j].parent), R));
  }
  pos(name) {
    return this.posOf(typeof name === 'number' ? name : this.i(name));
  }
  posOf(j) {
    const joint = this.sk.joints[j];
    if (joint.parent < 0) return this.rootPos;
    return add(this.posOf(joint.parent), mulMV(this.worldOf(joint.parent), joint.offset));
  }
  allPositions() {
    return this.sk.joints.map((_, j) => this.posOf(j));
  }

  /** Channel values for this pose; prev (the previous frame's values) keeps Euler angles continuous. */
  toChannels(prev = null) {
    const { joints, channelCount } = this.sk;
    const out = new Float64Array(channelCount);
    for (let j = 0; j < joints.length; j++) {
      const joint = joints[j];
      if (joint.isEndSite) continue;
      const parentW = joint.parent < 0 ? IDENTITY : this.worldOf(joint.parent);
      const local = mulMM(transpose(parentW), this.worldOf(j));
      let o = joint.channelOffset;
      if (joint.parent < 0) {
        out[o++] = this.rootPos[0];
        out[o++] = this.rootPos[1];
        out[o++] = this.rootPos[2];
      }
      const p = prev ? [prev[o], prev[o + 1], prev[o + 2]] : null;
      const [z, y, x] = matrixToEulerZYX(local, p);
      out[o] = z;
      out[o + 1] = y;
      out[o + 2] = x;
    }
    return out;
  }
}

/**
 * Two-bone IK: the middle joint for a chain root -> mid -> end with bone lengths l1, l2 reaching
 * target, bent towards pole (a direction). Returns { mid, end, bendNormal } where bendNormal
 * is the unit hinge axis cross(pole-side, reach direction) and end is the reachable target.
 */
export function twoBoneIK(root, target, l1, l2, pole, maxReach = 0.999) {
  let d = sub(target, root);
  let D = length(d);
  const dn = normalize(d);
  const Dmax = (l1 + l2) * maxReach;
  const Dmin = Math.abs(l1 - l2) + 1e-4;
  D = clamp(D, Dmin, Dmax);
  const end = madd(root, dn, D);
  const w = perpTo(pole, dn);
  const a = (l1 * l1 - l2 * l2 + D * D) / (2 * D);
  const h = Math.sqrt(Math.max(0, l1 * l1 - a * a));
  const mid = add(madd(root, dn, a), scale(w, h));
  return { mid, end, bendNormal: normalize(cross(w, dn)), reach: length(d) / (l1 + l2) };
}

/**
 * Leg: sets UpLeg and Leg world rotations so the ankle reaches `ankle` with the knee towards
 * `kneeDir`, and the Foot / ToeBase rotations to footR / toeR.
 */
export function solveLeg(pose, side, ankle, kneeDir, footR, toeR = footR) {
  const d = pose.sk.dims;
  const hip = pose.pos(`${side}UpLeg`);
  const ik = twoBoneIK(hip, ankle, d.thigh, d.shin, kneeDir);
  const x = ik.bendNormal; // knee hinge axis (the character's left)
  const yT = normalize(sub(hip, ik.mid));
  pose.setWorld(`${side}UpLeg`, fromAxes(x, yT, cross(x, yT)));
  const yS = normalize(sub(ik.mid, ik.end));
  pose.setWorld(`${side}Leg`, fromAxes(x, yS, cross(x, yS)));
  pose.setWorld(`${side}Foot`, footR);
  pose.setWorld(`${side}ToeBase`, toeR);
  return ik;
}

/**
 * Arm: sets Arm, ForeArm and Hand world rotations so the knuckles (HandIndex1) reach `knuckle`
 * with the hand pointing along handDir (wrist -> knuckles), the palm facing palmDir, and the
 * elbow bent towards elbowDir. The forearm takes the hand's pronation/supination (twist about
 * its own axis), so the wrist only flexes.
 */
export function solveArm(pose, side, knuckle, handDir, palmDir, elbowDir) {
  const d = pose.sk.dims;
  const sign = side === 'Left' ? 1 : -1; // bone direction = sign * local x
  const hd = normalize(handDir);
  const wrist = madd(knuckle, hd, -d.palm);
  const shoulder = pose.pos(`${side}Arm`);
  const ik = twoBoneIK(shoulder, wrist, d.upperArm, d.foreArm, elbowDir);
  // Upper arm: x along the bone, y = hinge axis (T-pose: forearm flexes towards +z).
  const xU = scale(normalize(sub(ik.mid, shoulder)), sign);
  const yU = scale(ik.bendNormal, -sign);
  pose.setWorld(`${side}Arm`, fromAxes(xU, yU, cross(xU, yU)));
  // Hand frame: x = sign * hand direction, palm (local -y) towards palmDir.
  const xH = scale(hd, sign);
  const yH = scale(perpTo(palmDir, xH), -1);
  const handR = fromAxes(xH, yH, cross(xH, yH));
  // Forearm: x along the forearm, y as close to the hand's y as the forearm axis allows.
  const xF = scale(normalize(sub(ik.end, ik.mid)), sign);
  const yF = perpTo(yH, xF);
  pose.setWorld(`${side}ForeArm`, fromAxes(xF, yF, cross(xF, yF)));
  pose.setWorld(`${side}Hand`, handR);
  // Forearm twist relative to the elbow hinge, for sanity checks (degrees, 0 = T-pose palm down).
  const twist = (Math.atan2(dot(cross(yU, yF), xF), dot(yU, yF)) * 180) / Math.PI;
  return { ...ik, twist };
}

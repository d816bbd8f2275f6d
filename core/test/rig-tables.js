// Rigs built in code for the rig tests (the conventions of the fixture rigs: Mixamo T-pose,
// Unreal mannequin A-pose with twist bones and a floor root, Rigify DEF- bones with a short
// spine, VRM humanoid names). One body layout (metres, facing +Z, left at +X), named four ways.
import { makeRig, rigRestPose } from '../rig/rig.js';

const rotZ = (p, c, deg) => {
  // p rotated about the Z axis through c
  const a = (deg * Math.PI) / 180,
    x = p[0] - c[0],
    y = p[1] - c[1];
  return [c[0] + x * Math.cos(a) - y * Math.sin(a), c[1] + x * Math.sin(a) + y * Math.cos(a), p[2]];
};

/** World rest positions of the body's points for one side (sx = +1 left, -1 right). */
function body(sx, armDrop) {
  const sh = [sx * 0.17, 1.45, 0];
  const arm = (p) => (armDrop ? rotZ(p, sh, -sx * armDrop) : p);
  return {
    hips: [0, 0.95, 0],
    spineA: [0, 1.05, -0.01],
    spineB: [0, 1.2, -0.02],
    chest: [0, 1.35, -0.02],
    neck: [0, 1.5, -0.01],
    head: [0, 1.6, 0],
    headTop: [0, 1.8, 0],
    clav: [sx * 0.03, 1.44, 0],
    shoulder: sh,
    elbow: arm([sx * 0.45, 1.45, 0]),
    wrist: arm([sx * 0.7, 1.45, 0]),
    index1: arm([sx * 0.8, 1.45, 0.02]),
    index2: arm([sx * 0.84, 1.45, 0.02]),
    indexEnd: arm([sx * 0.88, 1.45, 0.02]),
    thumb1: arm([sx * 0.73, 1.43, 0.04]),
    thumbEnd: arm([sx * 0.78, 1.42, 0.07]),
    hip: [sx * 0.09, 0.9, 0],
    knee: [sx * 0.09, 0.5, 0.01],
    ankle: [sx * 0.09, 0.08, -0.01],
    ball: [sx * 0.09, 0.02, 0.12],
    toeEnd: [sx * 0.09, 0.02, 0.2],
  };
}
const mid = (a, b) => a.map((x, k) => (x + b[k]) / 2);

export function mixamoRig() {
  const n = (s) => `mixamorig:${s}`;
  const c = body(1, 0);
  const rows = [
    [n('Hips'), null, c.hips],
    [n('Spine'), n('Hips'), c.spineA],
    [n('Spine1'), n('Spine'), c.spineB],
    [n('Spine2'), n('Spine1'), c.chest],
    [n('Neck'), n('Spine2'), c.neck],
    [n('Head'), n('Neck'), c.head],
    [n('HeadTop_End'), n('Head'), c.headTop],
  ];
  for (const [S, sx] of [
    ['Left', 1],
    ['Right', -1],
  ]) {
    const b = body(sx, 0);
    rows.push(
      [n(`${S}Shoulder`), n('Spine2'), b.clav],
      [n(`${S}Arm`), n(`${S}Shoulder`), b.shoulder],
      [n(`${S}ForeArm`), n(`${S}Arm`), b.elbow],
      [n(`${S}Hand`), n(`${S}ForeArm`), b.wrist],
      [n(`${S}HandIndex1`), n(`${S}Hand`), b.index1],
      [n(`${S}HandIndex2`), n(`${S}HandIndex1`), b.index2],
      [n(`${S}HandIndex3`), n(`${S}HandIndex2`), b.indexEnd],
      [n(`${S}HandThumb1`), n(`${S}Hand`), b.thumb1],
      [n(`${S}HandThumb2`), n(`${S}HandThumb1`), b.thumbEnd],
      [n(`${S}UpLeg`), n('Hips'), b.hip],
      [n(`${S}Leg`), n(`${S}UpLeg`), b.knee],
      [n(`${S}Foot`), n(`${S}Leg`), b.ankle],
      [n(`${S}ToeBase`), n(`${S}Foot`), b.ball],
      [n(`${S}Toe_End`), n(`${S}ToeBase`), b.toeEnd],
    );
  }
  return makeRig('mixamo', rows);
}

export function mannequinRig({ armDrop = 45 } = {}) {
  const c = body(1, 0);
  const rows = [
    ['root', null, [0, 0, 0]],
    ['pelvis', 'root', c.hips],
    ['spine_01', 'pelvis', c.spineA],
    ['spine_02', 'spine_01', c.spineB],
    ['spine_03', 'spine_02', c.chest],
    ['neck_01', 'spine_03', c.neck],
    ['head', 'neck_01', c.head],
  ];
  for (const [s, sx] of [
    ['l', 1],
    ['r', -1],
  ]) {
    const b = body(sx, armDrop);
    rows.push(
      [`clavicle_${s}`, 'spine_03', b.clav],
      [`upperarm_${s}`, `clavicle_${s}`, b.shoulder],
      [`upperarm_twist_01_${s}`, `upperarm_${s}`, mid(b.shoulder, b.elbow)],
      [`lowerarm_${s}`, `upperarm_${s}`, b.elbow],
      [`lowerarm_twist_01_${s}`, `lowerarm_${s}`, mid(b.elbow, b.wrist)],
      [`hand_${s}`, `lowerarm_${s}`, b.wrist],
      [`index_01_${s}`, `hand_${s}`, b.index1],
      [`index_02_${s}`, `index_01_${s}`, b.index2],
      [`thumb_01_${s}`, `hand_${s}`, b.thumb1],
      [`thigh_${s}`, 'pelvis', b.hip],
      [`thigh_twist_01_${s}`, `thigh_${s}`, mid(b.hip, b.knee)],
      [`calf_${s}`, `thigh_${s}`, b.knee],
      [`calf_twist_01_${s}`, `calf_${s}`, mid(b.knee, b.ankle)],
      [`foot_${s}`, `calf_${s}`, b.ankle],
      [`ball_${s}`, `foot_${s}`, b.ball],
    );
  }
  rows.push(['ik_foot_root', 'root', [0, 0, 0]]);
  return makeRig('mannequin', rows);
}

export function rigifyRig() {
  const c = body(1, 0);
  const rows = [
    ['DEF-spine', null, c.hips],
    ['DEF-spine.001', 'DEF-spine', c.spineB],
    ['DEF-spine.002', 'DEF-spine.001', c.chest],
    ['DEF-spine.003', 'DEF-spine.002', c.neck],
    ['DEF-spine.004', 'DEF-spine.003', c.head],
  ];
  for (const [s, sx] of [
    ['L', 1],
    ['R', -1],
  ]) {
    const b = body(sx, 0);
    rows.push(
      [`DEF-shoulder.${s}`, 'DEF-spine.002', b.clav],
      [`DEF-upper_arm.${s}`, `DEF-shoulder.${s}`, b.shoulder],
      [`DEF-upper_arm.${s}.001`, `DEF-upper_arm.${s}`, mid(b.shoulder, b.elbow)],
      [`DEF-forearm.${s}`, `DEF-upper_arm.${s}.001`, b.elbow],
      [`DEF-forearm.${s}.001`, `DEF-forearm.${s}`, mid(b.elbow, b.wrist)],
      [`DEF-hand.${s}`, `DEF-forearm.${s}.001`, b.wrist],
      [`DEF-thigh.${s}`, 'DEF-spine', b.hip],
      [`DEF-thigh.${s}.001`, `DEF-thigh.${s}`, mid(b.hip, b.knee)],
      [`DEF-shin.${s}`, `DEF-thigh.${s}.001`, b.knee],
      [`DEF-shin.${s}.001`, `DEF-shin.${s}`, mid(b.knee, b.ankle)],
      [`DEF-foot.${s}`, `DEF-shin.${s}.001`, b.ankle],
      [`DEF-toe.${s}`, `DEF-foot.${s}`, b.ball],
    );
  }
  return makeRig('rigify', rows);
}

export function vrmRig() {
  const c = body(1, 0);
  const rows = [
    ['hips', null, c.hips],
    ['spine', 'hips', c.spineA],
    ['chest', 'spine', c.spineB],
    ['upperChest', 'chest', c.chest],
    ['neck', 'upperChest', c.neck],
    ['head', 'neck', c.head],
  ];
  for (const [S, sx] of [
    ['left', 1],
    ['right', -1],
  ]) {
    const b = body(sx, 0);
    rows.push(
      [`${S}Shoulder`, 'upperChest', b.clav],
      [`${S}UpperArm`, `${S}Shoulder`, b.shoulder],
      [`${S}LowerArm`, `${S}UpperArm`, b.elbow],
      [`${S}Hand`, `${S}LowerArm`, b.wrist],
      [`${S}IndexProximal`, `${S}Hand`, b.index1],
      [`${S}ThumbMetacarpal`, `${S}Hand`, b.thumb1],
      [`${S}UpperLeg`, 'hips', b.hip],
      [`${S}LowerLeg`, `${S}UpperLeg`, b.knee],
      [`${S}Foot`, `${S}LowerLeg`, b.ankle],
      [`${S}Toes`, `${S}Foot`, b.ball],
    );
  }
  return makeRig('vrm', rows);
}

/** The same rig with every joint renamed bone0..N (for the topology fallback). */
export function stripNames(rig) {
  return { ...rig, name: `${rig.name}-stripped`, joints: rig.joints.map((j, i) => ({ ...j, name: `bone${i}` })) };
}

/** The rig turned half round about Y (facing -Z) with its joints renamed bone0..N. */
export function turnedStripped(rig) {
  const P = rigRestPose(rig).positions;
  return makeRig(
    `${rig.name}-turned`,
    rig.joints.map((j, i) => [
      `bone${i}`,
      j.parent < 0 ? null : `bone${j.parent}`,
      [-P[3 * i], P[3 * i + 1], -P[3 * i + 2]],
    ]),
  );
}

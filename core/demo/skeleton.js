// A CMU-like skeleton (same joint names, hierarchy and channel layout as the CMU BVH
// conversions) in metres, Y up, facing +Z, the character's left on +X. Rest pose: T-pose,
// legs straight down, arms straight out, every joint's rest frame aligned with the world, so a
// joint's world rotation is simply the rotation of its bone away from the T-pose.

const ROOT_CHANNELS = ['Xposition', 'Yposition', 'Zposition', 'Zrotation', 'Yrotation', 'Xrotation'];
const JOINT_CHANNELS = ['Zrotation', 'Yrotation', 'Xrotation'];

/**
 * Body measurements in metres for a 1.80 m body (scaled by height / 1.80). Standing straight,
 * the top of the head (Head_End) is at exactly `height`.
 */
export function bodyDimensions(height, { hipWidth = 1, shoulderWidth = 1 } = {}) {
  const s = height / 1.8;
  const d = {
    scale: s,
    height,
    hip: [0.085 * s * hipWidth, -0.07 * s, 0.04 * s], // root -> hip joint (left; right mirrors x)
    thigh: 0.44 * s,
    shin: 0.43 * s,
    ankleHeight: 0.08 * s,
    toe: [0, -0.06 * s, 0.13 * s], // ankle -> ball of the foot
    toeEnd: [0, 0, 0.06 * s],
    spine: [0, 0.11 * s, -0.01 * s], // Hips/LowerBack -> Spine (waist)
    spine1: [0, 0.15 * s, 0], // Spine -> Spine1 (chest)
    neck1: [0, 0.19 * s, 0.01 * s], // Spine1/Neck -> Neck1 (base of the neck)
    head: [0, 0.12 * s, 0.02 * s], // Neck1 -> Head (base of the skull)
    headEnd: [0, 0.21 * s, 0.0], // Head -> top of the head
    shoulder: [0.18 * s * shoulderWidth, 0.19 * s, 0], // Spine1/LeftShoulder -> LeftArm
    upperArm: 0.32 * s,
    foreArm: 0.265 * s,
    palm: 0.08 * s, // wrist -> LeftHandIndex1 (knuckles)
    finger: 0.05 * s,
    thumb: 0.035 * s,
  };
  d.legLength = d.thigh + d.shin;
  d.standingHipsY = d.ankleHeight + d.legLength - d.hip[1];
  d.armLength = d.upperArm + d.foreArm;
  return d;
}

const mirror = (v) => [-v[0], v[1], v[2]];

/**
 * makeSkeleton(dims) -> { joints, index } with joints in the Scene's Joint format
 * (depth-first file order, End Sites named "<parent>_End") and index: name -> joint index.
 */
export function makeSkeleton(d) {
  const joints = [];
  let channelOffset = 0;
  const add = (name, parent, offset, isEndSite = false) => {
    const channels = isEndSite ? [] : parent < 0 ? ROOT_CHANNELS : JOINT_CHANNELS;
    joints.push({
      name,
      parent,
      offset: offset.map((v) => Math.round(v * 1e6) / 1e6),
      channels: [...channels],
      channelOffset,
      isEndSite,
    });
    channelOffset += channels.length;
    return joints.length - 1;
  };
  const endSite = (parent, offset) => add(`${joints[parent].name}_End`, parent, offset, true);

  const hips = add('Hips', -1, [0, 0, 0]);
  for (const [side, hj, m] of [
    ['Left', 'LHipJoint', (v) => v],
    ['Right', 'RHipJoint', mirror],
  ]) {
    const hipJoint = add(hj, hips, [0, 0, 0]);
    const upLeg = add(`${side}UpLeg`, hipJoint, m(d.hip));
    const leg = add(`${side}Leg`, upLeg, [0, -d.thigh, 0]);
    const foot = add(`${side}Foot`, leg, [0, -d.shin, 0]);
    const toe = add(`${side}ToeBase`, foot, m(d.toe));
    endSite(toe, m(d.toeEnd));
  }
  const lowerBack = add('LowerBack', hips, [0, 0, 0]);
  const spine = add('Spine', lowerBack, d.spine);
  const spine1 = add('Spine1', spine, d.spine1);
  const neck = add('Neck', spine1, [0, 0, 0]);
  const neck1 = add('Neck1', neck, d.neck1);
  const head = add('Head', neck1, d.head);
  endSite(head, d.headEnd);
  for (const [side, thumbName, m] of [
    ['Left', 'LThumb', (v) => v],
    ['Right', 'RThumb', mirror],
  ]) {
    const shoulder = add(`${side}Shoulder`, spine1, [0, 0, 0]);
    const arm = add(`${side}Arm`, shoulder, m(d.shoulder));
    const fore = add(`${side}ForeArm`, arm, m([d.upperArm, 0, 0]));
    const hand = add(`${side}Hand`, fore, m([d.foreArm, 0, 0]));
    const fingerBase = add(`${side}FingerBase`, hand, [0, 0, 0]);
    const index1 = add(`${side}HandIndex1`, fingerBase, m([d.palm, 0, 0]));
    endSite(index1, m([d.finger, 0, 0]));
    const thumb = add(thumbName, hand, [0, 0, 0]);
    endSite(thumb, m([d.thumb, 0, d.thumb]));
  }
  const index = new Map(joints.map((j, i) => [j.name, i]));
  return { joints, index, channelCount: channelOffset };
}

// makeDemoScene(): a synthetic two-character close interaction, made with the project's own
// Scene model: a slow partner dance ("sway and turn"). The Lead (1.80 m) holds the Follow's
// lower back, the Follow (1.62 m) rests her hands on his shoulders; they face each other,
// shift their weight side to side, and turn 135 degrees as a couple in eight small steps.
// Pure and deterministic: no I/O, no randomness.

import { bodyDimensions, makeSkeleton } from './skeleton.js';
import { Pose, solveArm, solveLeg } from './pose.js';
import { SCORE_SECONDS, coupleHeading, footState, footSwings, weightSide } from './choreography.js';
import { add, clamp, madd, mulMM, mulMV, normalize, rotX, rotY, rotZ, sub, transpose } from './vec.js';

export const DEMO_TITLE = 'Demo: slow dance (sway and turn)';

/** Root-to-root distance along the facing direction, and each partner's shift to their own left. */
const SPACING = 0.4;
const STAGGER = 0.035;
const SWAY = 0.035; // lateral hip shift towards the weighted foot, m (x scale)
const LIFT = 0.06; // swing-foot clearance, m (x scale)
const TOE_OUT = 7; // degrees

const CAST = [
  {
    key: 'lead',
    name: 'Lead',
    file: 'demo-lead.bvh',
    height: 1.8,
    coupleSign: 1,
    lean: [3, 6],
    protract: 12,
    shrug: 0,
  },
  {
    key: 'follow',
    name: 'Follow',
    file: 'demo-follow.bvh',
    height: 1.62,
    coupleSign: -1,
    lean: [0, -3],
    protract: 6,
    shrug: 6,
    hipWidth: 1.06,
    shoulderWidth: 0.94,
  },
];

const yawDir = (deg) => mulMV(rotY(deg), [0, 0, 1]);
const leftDir = (deg) => mulMV(rotY(deg), [1, 0, 0]);

/** Ground position (y = 0) and yaw of each partner at score time t. */
function placement(t) {
  const h = coupleHeading(t);
  const f = yawDir(h),
    l = leftDir(h);
  return {
    heading: h,
    lead: { ground: madd(madd([0, 0, 0], f, -SPACING / 2), l, STAGGER), yaw: h },
    follow: { ground: madd(madd([0, 0, 0], f, SPACING / 2), l, -STAGGER), yaw: h + 180 },
  };
}

function makeActor(spec) {
  const dims = bodyDimensions(spec.height, spec);
  const sk = { ...makeSkeleton(dims), dims };
  const s = dims.scale;
  const home = (side) => (t) => {
    const p = placement(t)[spec.key];
    const m = side === 'Left' ? 1 : -1;
    const pos = add(p.ground, mulMV(rotY(p.yaw), [m * 0.1 * s, dims.ankleHeight, dims.hip[2]]));
    return { pos, yaw: p.yaw + m * TOE_OUT };
  };
  // couple side of each foot: the Lead's left is couple-left, the Follow's left is couple-right
  const swings = {
    Left: footSwings(spec.coupleSign),
    Right: footSwings(-spec.coupleSign),
  };
  return { spec, dims, sk, s, home: { Left: home('Left'), Right: home('Right') }, swings };
}

/** Hips, spine, legs and feet at time t (no arms, no head aim yet). */
function corePose(actor, t) {
  const { spec, dims, sk, s } = actor;
  const pose = new Pose(sk);
  const pl = placement(t);
  const me = pl[spec.key];
  const W = weightSide(t);
  const wc = W * spec.coupleSign; // weight side in the character's own terms (+1 = own left)
  const yawR = rotY(me.yaw);
  const hipsR = mulMM(yawR, mulMM(rotZ(3 * wc), rotX(1)));
  const root = madd(me.ground, leftDir(pl.heading), W * SWAY * s);

  const feet = {};
  for (const side of ['Left', 'Right']) {
    const st = footState(t, actor.swings[side], actor.home[side]);
    const u = st.swing;
    const lift = u === null ? 0 : LIFT * s * Math.sin(Math.PI * u);
    feet[side] = {
      ankle: [st.pos[0], st.pos[1] + lift, st.pos[2]],
      footR: mulMM(rotY(st.yaw), rotX(u === null ? 0 : 10 * Math.sin(Math.PI * u))),
      yaw: st.yaw,
    };
  }
  // Hips height: soft knees, a little lower mid weight-transfer, never over-stretching a leg.
  let y = dims.standingHipsY - 0.003 * s - 0.006 * s * (1 - Math.abs(W));
  const maxLeg = dims.legLength * 0.996;
  for (const side of ['Left', 'Right']) {
    const m = side === 'Left' ? 1 : -1;
    const off = mulMV(hipsR, [m * dims.hip[0], dims.hip[1], dims.hip[2]]);
    const a = feet[side].ankle;
    const dx = root[0] + off[0] - a[0],
      dz = root[2] + off[2] - a[2];
    const yMax = a[1] - off[1] + Math.sqrt(Math.max(0, maxLeg * maxLeg - dx * dx - dz * dz));
    y = Math.min(y, yMax);
  }
  pose.rootPos = [root[0], y, root[2]];
  pose.setWorld('Hips', hipsR);
  pose.setLocal('LowerBack', rotZ(-1.2 * wc));
  pose.setLocal('Spine', mulMM(rotZ(-1.2 * wc), rotX(spec.lean[0])));
  pose.setLocal('Spine1', mulMM(rotZ(-0.8 * wc), rotX(spec.lean[1])));
  // Shoulder girdle: reach forward (protraction) and, for raised arms, a small shrug.
  pose.setLocal('LeftShoulder', mulMM(rotY(-spec.protract), rotZ(spec.shrug)));
  pose.setLocal('RightShoulder', mulMM(rotY(spec.protract), rotZ(-spec.shrug)));

  const pelvisFwd = yawDir(me.yaw);
  for (const side of ['Left', 'Right']) {
    const f = feet[side];
    const kneeDir = normalize(add(yawDir(f.yaw), pelvisFwd));
    solveLeg(pose, side, f.ankle, kneeDir, f.footR);
  }
  return pose;
}

/** Head and neck turn to look at the partner's eyes. */
function aimHead(pose, actor, partnerPose, partner, t) {
  const s = actor.s,
    ps = partner.s;
  const chest = pose.world('Spine1');
  const eyes = add(pose.pos('Head'), mulMV(chest, [0, 0.09 * s, 0.07 * s]));
  const target = add(partnerPose.pos('Head'), mulMV(partnerPose.world('Spine1'), [0, 0.09 * ps, 0.07 * ps]));
  const l = mulMV(transpose(chest), sub(target, eyes));
  const yaw = (Math.atan2(l[0], l[2]) * 180) / Math.PI;
  // The eyes do part of the work: the head turns at most 28 degrees up or down.
  const pitch = clamp((Math.atan2(-l[1], Math.hypot(l[0], l[2])) * 180) / Math.PI, -28, 28);
  const tilt = 3 * Math.sin((2 * Math.PI * t) / 3.2 + (actor.spec.coupleSign > 0 ? 0 : 1.3));
  pose.setLocal('Neck1', mulMM(rotY(0.4 * yaw), rotX(0.4 * pitch)));
  pose.setLocal('Head', mulMM(rotZ(tilt), mulMM(rotY(0.6 * yaw), rotX(0.6 * pitch))));
}

/** Lead's hands on the Follow's lower back. */
function leadArms(pose, actor, fPose, follow) {
  const FW = fPose.world('Spine');
  const base = fPose.pos('Spine');
  const fs = follow.s;
  const R = pose.world('Hips');
  const out = {};
  for (const [side, m] of [
    ['Left', 1],
    ['Right', -1],
  ]) {
    // Lead's left hand goes to her right side (her -x), and vice versa.
    const knuckle = add(base, mulMV(FW, [-m * 0.05 * fs, 0.06 * fs, -0.058 * fs]));
    const handDir = mulMV(FW, normalize([m, -0.05, -0.3]));
    const palmDir = mulMV(FW, [0, 0, 1]);
    const elbowDir = mulMV(R, [m, -0.5, -0.5]);
    out[side] = solveArm(pose, side, knuckle, handDir, palmDir, elbowDir);
  }
  return out;
}

/** Follow's arms around the Lead's neck: forearms over his shoulders, hands behind his neck. */
function followArms(pose, actor, lPose, lead) {
  const LW = lPose.world('Spine1');
  const ls = lead.s;
  const R = pose.world('Hips');
  // his neck: 80 % of the way from the base of the neck to the base of the skull, in the neck's frame
  const NW = lPose.world('Neck1');
  const neck = add(lPose.pos('Neck1'), mulMV(NW, [0, 0.8 * lead.dims.head[1], 0.8 * lead.dims.head[2]]));
  const out = {};
  for (const [side, m] of [
    ['Left', 1],
    ['Right', -1],
  ]) {
    // Her left hand goes to the right side of his neck (his -x), and vice versa.
    const knuckle = add(neck, mulMV(NW, [-m * 0.03 * ls, 0, -0.05 * ls]));
    const handDir = mulMV(LW, normalize([m * 0.6, -0.15, -0.8]));
    const palmDir = mulMV(LW, [m * 0.5, 0, 1]);
    const elbowDir = mulMV(R, [m, -0.4, 0]); // elbows out to the sides, resting over his shoulders
    out[side] = solveArm(pose, side, knuckle, handDir, palmDir, elbowDir);
  }
  return out;
}

/** Both partners' poses at score time t: { lead, follow, ik } (ik: arm IK diagnostics). */
export function demoPoses(t, actors = makeActors()) {
  const [L, F] = actors;
  const lead = corePose(L, t);
  const follow = corePose(F, t);
  aimHead(lead, L, follow, F, t);
  aimHead(follow, F, lead, L, t);
  const ik = { lead: leadArms(lead, L, follow, F), follow: followArms(follow, F, lead, L) };
  return { lead, follow, ik };
}

export function makeActors() {
  return CAST.map(makeActor);
}

/**
 * makeDemoScene({ seconds = 8, fps = 30 }) -> Scene with two characters ('Lead', 'Follow'),
 * CMU-like skeletons in metres (unitMeters 1), Y up, no rest frame. The 8 s choreography is
 * time-scaled to `seconds`.
 */
export function makeDemoScene({ seconds = 8, fps = 30 } = {}) {
  if (!(seconds > 0) || !(fps > 0)) throw new Error('makeDemoScene: seconds and fps must be positive');
  const frameCount = Math.round(seconds * fps);
  const actors = makeActors();
  const motions = actors.map((a) => new Float64Array(frameCount * a.sk.channelCount));
  const prev = actors.map(() => null);
  for (let f = 0; f < frameCount; f++) {
    const t = (f / fps) * (SCORE_SECONDS / seconds);
    const poses = demoPoses(t, actors);
    [poses.lead, poses.follow].forEach((pose, k) => {
      const ch = pose.toChannels(prev[k]);
      motions[k].set(ch, f * ch.length);
      prev[k] = ch;
    });
  }
  const characters = actors.map((a, k) => ({
    name: a.spec.name,
    source: { file: a.spec.file, format: 'bvh' },
    unitMeters: 1,
    frameTime: 1 / fps,
    frameCount,
    channelCount: a.sk.channelCount,
    joints: a.sk.joints.map((j) => ({ ...j, offset: [...j.offset], channels: [...j.channels] })),
    motion: motions[k],
    restFrame: null,
  }));
  return { fps, frameCount, characters };
}

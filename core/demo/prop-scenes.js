// Synthetic scenes with props (issue 18's test data), made with the demo's skeleton and IK:
//   carry  two people (1.80 m, 1.65 m) face to face carry a box (40 x 30 x 50 cm) between their
//          hands, lifting it and swaying it side to side; the box is a moving prop
//   lean   the same carry with each carrier's hips pushed back 2 cm in turn (leaning back against
//          the load), so that their centre of gravity comes within a few millimetres of their
//          heels: at 10 % larger it leaves the support polygon unless balance holds it (the
//          paper's section 6.4 case; the carry itself keeps it mid-foot at any scale)
//   sit    a person (1.75 m) sits down on a stool (a fixed prop), stays, and stands up
//   wall   a person (1.70 m) leans a hand on a wall (a fixed prop) and sways
// Each hand is put on the prop's surface by the arm IK, so the input's contacts are exact.
// Pure and deterministic: makePropScene(name) -> { characters, props } (Scene characters, Props).
import { bodyDimensions, makeSkeleton } from './skeleton.js';
import { Pose, solveArm, solveLeg } from './pose.js';
import { add, madd, mulMV, rotX, rotY, rotZ, smoothstep } from './vec.js';

export const PROP_SCENES = ['carry', 'lean', 'sit', 'wall'];
const FPS = 30;
const LEAN = { reach: -0.02, names: ['reacher-a', 'reacher-b', 'load'] };

function actor(height) {
  const dims = bodyDimensions(height);
  return { dims, sk: { ...makeSkeleton(dims), dims }, s: dims.scale };
}

// hips, spine and planted legs of a body standing at ground (x, z) facing yaw
function body(a, { ground, yaw, drop = 0, shift = [0, 0], lean = 0 }) {
  const { dims, sk, s } = a;
  const pose = new Pose(sk);
  const R = rotY(yaw);
  pose.rootPos = add([ground[0], 0, ground[1]], mulMV(R, [shift[0], dims.standingHipsY - 0.004 * s - drop, shift[1]]));
  pose.setWorld('Hips', R);
  pose.setLocal('Spine', rotX(lean));
  for (const [side, m] of [
    ['Left', 1],
    ['Right', -1],
  ]) {
    const ankle = add([ground[0], 0, ground[1]], mulMV(R, [m * 0.1 * s, dims.ankleHeight, dims.hip[2]]));
    solveLeg(pose, side, ankle, mulMV(R, [0, 0, 1]), R);
  }
  return pose;
}

function hangArm(pose, side) {
  const m = side === 'Left' ? 1 : -1;
  pose.setLocal(`${side}Arm`, rotZ(-m * 80));
}

const localPoint = (prop, f, p) => {
  const o = f * 12,
    q = prop.pose;
  return [0, 1, 2].map((r) => q[o + 3 * r] * p[0] + q[o + 3 * r + 1] * p[1] + q[o + 3 * r + 2] * p[2] + q[o + 9 + r]);
};
const localDir = (prop, f, d) =>
  [0, 1, 2].map(
    (r) =>
      prop.pose[f * 12 + 3 * r] * d[0] + prop.pose[f * 12 + 3 * r + 1] * d[1] + prop.pose[f * 12 + 3 * r + 2] * d[2],
  );

function staticProp(name, box, translation) {
  const pose = Float64Array.from([1, 0, 0, 0, 1, 0, 0, 0, 1, ...translation]);
  return {
    name,
    source: { file: `${name}.glb`, format: 'glb' },
    kind: 'fixed',
    scaleWith: null,
    box,
    frameTime: 1 / FPS,
    frameCount: 1,
    pose,
  };
}

function character(name, a, poses) {
  const frameCount = poses.length;
  const motion = new Float64Array(frameCount * a.sk.channelCount);
  let prev = null;
  poses.forEach((p, f) => {
    const ch = p.toChannels(prev);
    motion.set(ch, f * ch.length);
    prev = ch;
  });
  return {
    name,
    source: { file: `${name}.bvh`, format: 'bvh' },
    unitMeters: 1,
    frameTime: 1 / FPS,
    frameCount,
    channelCount: a.sk.channelCount,
    joints: a.sk.joints.map((j) => ({ ...j, offset: [...j.offset], channels: [...j.channels] })),
    motion,
    restFrame: null,
  };
}

// lean: the bodies bent forward (degrees), apart: each stands this far from the box's centre (m),
// reach: the largest forward shift of the hips (m), A's at t = 1 s, B's at t = 3 s
function carry({ lean = 8, apart = 0.5, reach = 0, boxY = 0.92, names = ['carrier-a', 'carrier-b', 'box'] } = {}) {
  const frames = 4 * FPS;
  const A = actor(1.8),
    B = actor(1.65);
  const half = [0.2, 0.15, 0.25];
  const pose = new Float64Array(frames * 12);
  for (let f = 0; f < frames; f++) {
    const t = f / FPS;
    const R = rotY(6 * Math.sin((2 * Math.PI * t) / 4));
    pose.set([...R, 0.08 * Math.sin((2 * Math.PI * t) / 2), boxY + 0.1 * smoothstep(t / 1.5), 0], f * 12);
  }
  const box = {
    name: names[2],
    source: { file: `${names[2]}.glb`, format: 'glb' },
    kind: 'moving',
    scaleWith: null,
    box: { min: half.map((h) => -h), max: [...half] },
    frameTime: 1 / FPS,
    frameCount: frames,
    pose,
  };
  const cast = [
    { a: A, ground: [0, -apart], yaw: 0, end: -1, phase: 0 },
    { a: B, ground: [0, apart], yaw: 180, end: 1, phase: Math.PI },
  ];
  const poses = cast.map(() => []);
  for (let f = 0; f < frames; f++) {
    const boxX = pose[f * 12 + 9];
    cast.forEach((c, k) => {
      const R = rotY(c.yaw);
      const local = mulMV(rotY(-c.yaw), [boxX, 0, 0]);
      const forward = reach * 0.5 * (1 - Math.cos((2 * Math.PI * f) / (2 * FPS) + c.phase)) ** 2;
      const p = body(c.a, { ground: c.ground, yaw: c.yaw, shift: [0.4 * local[0], forward], lean, drop: 0.02 * c.a.s });
      const r = 0.035 * c.a.s;
      for (const [side, m] of [
        ['Left', 1],
        ['Right', -1],
      ]) {
        const faceX = m * (c.yaw === 0 ? 1 : -1); // the body's left is the box's +x for A, -x for B
        const knuckle = localPoint(box, f, [faceX * (half[0] + r), 0, c.end * (half[2] - 0.05)]);
        const handDir = localDir(box, f, [0, 0, -c.end]);
        const palmDir = localDir(box, f, [-faceX, 0, 0]);
        solveArm(p, side, knuckle, handDir, palmDir, mulMV(R, [m, -1, -0.3]));
      }
      poses[k].push(p);
    });
  }
  return { characters: [character(names[0], A, poses[0]), character(names[1], B, poses[1])], props: [box] };
}

function sit() {
  const frames = 6 * FPS;
  const a = actor(1.75),
    s = a.s;
  const seat = 0.46,
    ankleZ = 0;
  const sitZ = ankleZ - 0.47 * s,
    standZ = ankleZ - a.dims.hip[2];
  // the stool: under the hips and thighs of the sitting body; the thigh capsules rest on its top
  const stool = staticProp('stool', { min: [-0.23, -seat, -0.2], max: [0.23, 0, 0.22] }, [0, seat, sitZ]);
  const poses = [];
  for (let f = 0; f < frames; f++) {
    const t = f / FPS;
    const down = smoothstep((t - 1) / 1.5) * (1 - smoothstep((t - 4) / 1.5));
    const back = smoothstep((t - 0.8) / 1.2) * (1 - smoothstep((t - 4.3) / 1.2));
    const lean =
      25 * Math.sin(Math.PI * Math.min(1, Math.max(0, (t - 1) / 1.5))) +
      25 * Math.sin(Math.PI * Math.min(1, Math.max(0, (t - 4) / 1.5)));
    const hipsY = a.dims.standingHipsY - 0.004 * s;
    const drop = down * (hipsY - (seat + 0.12 * s));
    const p = body(a, { ground: [0, ankleZ - a.dims.hip[2]], yaw: 0, drop, shift: [0, back * (sitZ - standZ)], lean });
    for (const [side, m] of [
      ['Left', 1],
      ['Right', -1],
    ]) {
      const hip = p.pos(`${side}UpLeg`),
        knee = p.pos(`${side}Leg`);
      const knuckle = add(madd(hip, [knee[0] - hip[0], knee[1] - hip[1], knee[2] - hip[2]], 0.75), [0, 0.09 * s, 0]);
      solveArm(p, side, knuckle, [0, -0.3, 1], [0, -1, 0], [m, -0.3, -1]);
    }
    poses.push(p);
  }
  return { characters: [character('sitter', a, poses)], props: [stool] };
}

function wall() {
  const frames = 4 * FPS;
  const a = actor(1.7),
    s = a.s;
  const face = 0.6,
    handY = 1.3;
  const wallProp = staticProp('wall', { min: [0, -1, -0.8], max: [0.1, 1, 0.8] }, [face, handY, 0]);
  const poses = [];
  for (let f = 0; f < frames; f++) {
    const t = f / FPS;
    const lean = 0.06 * (1 - Math.cos((2 * Math.PI * t) / 2));
    const p = body(a, { ground: [0, 0], yaw: 0, shift: [lean, 0.02 * Math.sin((2 * Math.PI * t) / 4)] });
    p.setLocal('Spine1', rotZ(-25 * lean));
    solveArm(p, 'Left', [face - 0.035 * s, handY, 0.0], [0, 1, 0.15], [1, 0, 0], [0.2, -1, -0.6]);
    hangArm(p, 'Right');
    poses.push(p);
  }
  return { characters: [character('leaner', a, poses)], props: [wallProp] };
}

/** makePropScene(name, tune): tune overrides the lean scene's shape (its keys: LEAN's; for tuning). */
export function makePropScene(name, tune = {}) {
  if (name === 'carry') return carry();
  if (name === 'lean') return carry({ ...LEAN, ...tune });
  if (name === 'sit') return sit();
  if (name === 'wall') return wall();
  throw new Error(`makePropScene: no scene '${name}' (${PROP_SCENES.join(', ')})`);
}

// Lengths and motion on the user's rig: lengthScale 1 for the capture's own skeleton and the
// rig's rest distances otherwise (through twist bones); a T-pose capture on an A-pose rig takes
// the capture's bone directions (not its rest pose plus 45 degrees); the solved path puts the
// rig's mapped joints on the solved positions when the lengths agree.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { parseBVH } from '../formats/bvh.js';
import { makeScene } from '../scene/scene.js';
import { forwardKinematics } from '../scene/fk.js';
import { buildSolverInput } from '../solver/solver-input.js';
import { autoMap, validateMapping } from '../rig/mapping.js';
import { makeRig, rigFromCharacter, rigRestPose } from '../rig/rig.js';
import { rigMotion, rigTransfer } from '../rig/pose.js';
import { readRig } from '../rig/read-rig.js';
import { cmuFiles, repoRoot } from '../../tests/data-dir.js';

const source = parseBVH(fs.readFileSync(cmuFiles()[0], 'utf8'), { file: 'a.bvh', name: 'A' });
const scene = makeScene([source]);
const fixture = (name) =>
  readRig(fs.readFileSync(`${repoRoot}/tests/fixtures/rigs/${name}.glb`), { file: `${name}.glb` });
const setup = (rig, opts = {}) => {
  const targetToSource = validateMapping(autoMap(source, rig), source, rig);
  const end = opts.end ?? scene.frameCount - 1;
  const input = buildSolverInput(scene, { fps: 30, end, targets: [{ rig, targetToSource }] });
  return { targetToSource, input, tr: rigTransfer(source, rig, targetToSource, input.vertexInfo.jointToVertex[0]) };
};
const angle = (a, b) => {
  const c = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / Math.hypot(...a) / Math.hypot(...b);
  return (Math.acos(Math.min(1, c)) * 180) / Math.PI;
};
const at = (P, o) => [P[o], P[o + 1], P[o + 2]];
const minus = (a, b) => a.map((x, k) => x - b[k]);

test('lengthScale: 1 on every bone for the capture itself', () => {
  const { input } = setup(rigFromCharacter(source), { end: 20 });
  for (const b of input.bones) {
    assert.ok(Math.abs(b.lengthScale - 1) < 1e-12, `${source.joints[b.joint].name} ${b.lengthScale}`);
  }
});

test('lengthScale: the rig rest distance over the capture bone, through twist bones; fingers inherit', async () => {
  const rig = await fixture('mannequin');
  const { input } = setup(rig, { end: 20 });
  const P = rigRestPose(rig).positions,
    name = (n) => rig.joints.findIndex((j) => j.name === n);
  const d = (a, b) => Math.hypot(...minus(at(P, 3 * name(a)), at(P, 3 * name(b))));
  const capture = (j) => Math.hypot(...source.joints[j].offset) * source.unitMeters;
  const bone = (n) => input.bones.find((b) => source.joints[b.joint].name === n);
  const want = {
    LeftForeArm: d('upperarm_l', 'lowerarm_l'),
    LeftHand: d('lowerarm_l', 'hand_l'),
    LeftLeg: d('thigh_l', 'calf_l'),
    RightFoot: d('calf_r', 'foot_r'),
    LeftArm: d('spine_03', 'upperarm_l'),
    Head: d('neck_01', 'head'),
  };
  for (const [n, m] of Object.entries(want)) {
    const b = bone(n);
    const got = b.lengthScale * capture(b.joint);
    assert.ok(Math.abs(got - m) < 1e-9, `${n}: ${got} vs ${m}`);
  }
  // the capture's fingers: the rig has none, they take the hand's ratio
  assert.equal(bone('LeftHandIndex1').lengthScale, bone('LeftHand').lengthScale);
  // capsule radii the skin does not give (capture fingers) scale with the rig's height against the capture's
  const ref = buildSolverInput(scene, { fps: 30, end: 20 });
  const lt = input.lengthTargets[0],
    k = lt.heightRatio;
  assert.ok(Math.abs(k - 1) > 0.01, `height ratio ${k}`);
  let unskinned = 0;
  input.bones.forEach((b, i) => {
    if (lt.radii[lt.segmentOfJoint.get(b.joint)] !== null) return;
    assert.ok(Math.abs(b.radius - ref.bones[i].radius * k) < 1e-12);
    unskinned++;
  });
  assert.ok(unskinned > 0);
});

for (const name of ['mannequin', 'rigify', 'mixamo', 'vrm']) {
  test(`naive copy onto the ${name} fixture: every mapped bone points where the capture's does`, async () => {
    const rig = await fixture(name);
    const { input, tr, targetToSource } = setup(rig);
    const m = rigMotion(tr, { frames: input.frames, refFrameOf: (f) => input.frameMap[f], floorY: input.floorY });
    const J = rig.joints.length,
      S = source.joints.length;
    const p = new Float64Array(3 * S);
    let worst = 0,
      checked = 0;
    for (let f = 0; f < input.frames; f++) {
      forwardKinematics(source, Math.round(input.frameMap[f]), p);
      rig.joints.forEach((_, t) => {
        if (tr.dirs[t].length !== 1) return; // a joint with several bones (hips, chest) fits them in least squares
        const c = tr.dirs[t][0];
        const a = minus(at(m.world, 3 * (f * J + c)), at(m.world, 3 * (f * J + t)));
        const b = minus(at(p, 3 * targetToSource[c]), at(p, 3 * targetToSource[t]));
        worst = Math.max(worst, angle(a, b));
        checked++;
      });
    }
    assert.ok(checked > input.frames * 10, `${checked} bones checked`);
    assert.ok(worst < 3, `worst ${worst.toFixed(2)} degrees`);
  });
}

/** The capture's own skeleton in an A-pose (arms 45 degrees down) with its joint axes turned at random. */
function aPoseCapture() {
  const base = rigFromCharacter(source),
    P = rigRestPose(base).positions;
  let seed = 7;
  const rnd = () => {
    seed = (seed * 16807) % 2147483647;
    return seed / 2147483647 - 0.5;
  };
  const under = (j, root) => {
    for (let x = j; x >= 0; x = base.joints[x].parent) if (x === root) return true;
    return false;
  };
  const pivots = ['LeftArm', 'RightArm'].map((n) => base.joints.findIndex((j) => j.name === n));
  const rows = base.joints.map((j, i) => {
    let q = at(P, 3 * i);
    pivots.forEach((pv, s) => {
      if (!under(i, pv) || i === pv) return;
      const c = at(P, 3 * pv),
        a = ((s === 0 ? -45 : 45) * Math.PI) / 180,
        x = q[0] - c[0],
        y = q[1] - c[1];
      q = [c[0] + x * Math.cos(a) - y * Math.sin(a), c[1] + x * Math.sin(a) + y * Math.cos(a), q[2]];
    });
    const r = [rnd(), rnd(), rnd(), rnd() + 1],
      n = Math.hypot(...r);
    return [j.name, j.parent < 0 ? null : base.joints[j.parent].name, q, r.map((v) => v / n)];
  });
  return makeRig('capture-apose', rows);
}

test("solved path: an A-pose rig with the capture's lengths lands on the solved positions", () => {
  const rig = aPoseCapture();
  const { input, tr, targetToSource } = setup(rig);
  const m = rigMotion(tr, {
    frames: input.frames,
    refFrameOf: (f) => input.frameMap[f],
    positions: input.positions,
    vertices: input.vertices,
  });
  const J = rig.joints.length,
    j2v = input.vertexInfo.jointToVertex[0];
  let worst = 0;
  for (let f = 0; f < input.frames; f++) {
    targetToSource.forEach((s, t) => {
      if (s < 0) return;
      const solved = at(input.positions, 3 * (f * input.vertices + j2v[s]));
      worst = Math.max(worst, Math.hypot(...minus(at(m.world, 3 * (f * J + t)), solved)));
    });
  }
  assert.ok(worst < 1e-6, `worst ${worst} m`);
  // and the naive copy of the same rig gives the same posture (rest alignment), off only by root motion scaling
  const naive = rigMotion(tr, { frames: input.frames, refFrameOf: (f) => input.frameMap[f], floorY: input.floorY });
  const arm = rig.joints.findIndex((j) => j.name === 'LeftArm');
  const fore = rig.joints.findIndex((j) => j.name === 'LeftForeArm');
  for (let f = 0; f < input.frames; f += 10) {
    const a = minus(at(naive.world, 3 * (f * J + fore)), at(naive.world, 3 * (f * J + arm)));
    const b = minus(at(m.world, 3 * (f * J + fore)), at(m.world, 3 * (f * J + arm)));
    assert.ok(angle(a, b) < 1e-3, `frame ${f}: ${angle(a, b)} degrees`);
  }
});

test("capsule radii from the skin: the fixtures' limb tubes as Blender made them", async () => {
  const truth = JSON.parse(fs.readFileSync(`${repoRoot}/tests/fixtures/rigs/rigs.json`, 'utf8'));
  for (const name of ['mixamo', 'mannequin', 'rigify', 'vrm']) {
    const rig = await fixture(name);
    const { input } = setup(rig, { end: 5 });
    const lt = input.lengthTargets[0];
    const tube = new Map(truth[name].joints.map((j) => [j.name, j.radius]));
    let checked = 0;
    const limbs = [
      'LeftLeg',
      'LeftFoot',
      'RightLeg',
      'RightFoot',
      'LeftForeArm',
      'LeftHand',
      'RightForeArm',
      'RightHand',
      'Head',
    ];
    for (const n of limbs) {
      const j = source.joints.findIndex((x) => x.name === n);
      const s = lt.segments[lt.segmentOfJoint.get(j)];
      // the rig bone that ends at the segment's lower joint
      const want = tube.get(rig.joints[rig.joints[s.pair[1]].parent].name);
      const bone = input.bones.find((b) => b.joint === j);
      assert.ok(Math.abs(bone.radius - want) <= 0.1 * want, `${name} ${n}: ${bone.radius.toFixed(4)} vs ${want}`);
      checked++;
    }
    assert.equal(checked, 9);
  }
  // without a mesh: the body model's radius scaled with the height
  const { input } = setup(rigFromCharacter(source), { end: 5 });
  const ref = buildSolverInput(scene, { fps: 30, end: 5 });
  input.bones.forEach((b, i) => assert.ok(Math.abs(b.radius - ref.bones[i].radius) < 1e-12));
});

test("limb IK: the rig's ankles and wrists land on solved ones the rig can reach", () => {
  const rig = aPoseCapture();
  const { input, tr, targetToSource } = setup(rig, { end: 60 });
  // every solved ankle and wrist 2 cm closer to its hip or shoulder: reachable, off the rig's plain aim
  const positions = Float64Array.from(input.positions),
    V = input.vertices,
    j2v = input.vertexInfo.jointToVertex[0];
  const names = (n) => source.joints.findIndex((j) => j.name === n);
  const ends = [
    ['LeftUpLeg', 'LeftFoot'],
    ['RightUpLeg', 'RightFoot'],
    ['LeftArm', 'LeftHand'],
    ['RightArm', 'RightHand'],
  ];
  for (let f = 0; f < input.frames; f++) {
    for (const [root, end] of ends) {
      const r = (f * V + j2v[names(root)]) * 3,
        e = (f * V + j2v[names(end)]) * 3;
      const d = Math.hypot(...minus(at(positions, e), at(positions, r)));
      for (let k = 0; k < 3; k++) positions[e + k] -= ((positions[e + k] - positions[r + k]) / d) * 0.02;
    }
  }
  const J = rig.joints.length;
  const error = (limbIK) => {
    const m = rigMotion(tr, {
      frames: input.frames,
      refFrameOf: (f) => input.frameMap[f],
      positions,
      vertices: V,
      limbIK,
    });
    let worst = 0;
    for (let f = 0; f < input.frames; f++) {
      for (const [, end] of ends) {
        const t = targetToSource.indexOf(names(end));
        const solved = at(positions, 3 * (f * V + j2v[names(end)]));
        worst = Math.max(worst, Math.hypot(...minus(at(m.world, 3 * (f * J + t)), solved)));
      }
    }
    return worst;
  };
  assert.ok(error(false) > 0.005, `without IK the ends are off by ${error(false)} m`);
  assert.ok(error(true) < 1e-6, `with IK ${error(true)} m`);
});

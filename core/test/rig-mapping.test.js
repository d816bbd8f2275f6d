// Joint mapping: the name rules put every joint of each rig convention into its slot, the
// capture maps onto itself one to one, the topology fallback finds the same slots without
// names, and a non-humanoid or a bad user mapping is refused with the joints named.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { parseBVH } from '../formats/bvh.js';
import { autoMap, validateMapping } from '../rig/mapping.js';
import { splitSide } from '../rig/slots.js';
import { makeRig, rigFromCharacter } from '../rig/rig.js';
import { readRig } from '../rig/read-rig.js';
import { cmuFiles, repoRoot } from '../../tests/data-dir.js';
import { mannequinRig, mixamoRig, rigifyRig, stripNames, turnedStripped, vrmRig } from './rig-tables.js';

const source = parseBVH(fs.readFileSync(cmuFiles()[0], 'utf8'), { file: 'a.bvh', name: 'A' });
const mirror = (slots) =>
  slots.replace(/left/g, 'right').replace(/Left/g, 'Right').replace(/_l\b/g, '_r').replace(/\.L\b/g, '.R');

// slot=targetJoint for the trunk and the left side; the right side is the mirror image
const EXPECTED = {
  mixamo: [
    'hips=mixamorig:Hips spine0=mixamorig:Spine spine1=mixamorig:Spine1 spine2=mixamorig:Spine2',
    'neck0=mixamorig:Neck head=mixamorig:Head headEnd=mixamorig:HeadTop_End',
    'leftShoulder=mixamorig:LeftShoulder leftUpperArm=mixamorig:LeftArm',
    'leftForearm=mixamorig:LeftForeArm leftHand=mixamorig:LeftHand',
    'leftIndex1=mixamorig:LeftHandIndex1 leftThumb1=mixamorig:LeftHandThumb1',
    'leftThigh=mixamorig:LeftUpLeg leftShin=mixamorig:LeftLeg leftFoot=mixamorig:LeftFoot',
    'leftToe=mixamorig:LeftToeBase leftToeEnd=mixamorig:LeftToe_End',
  ].join(' '),
  mannequin: [
    'hips=pelvis spine0=spine_01 spine1=spine_02 spine2=spine_03 neck0=neck_01 head=head',
    'leftShoulder=clavicle_l leftUpperArm=upperarm_l leftForearm=lowerarm_l leftHand=hand_l',
    'leftIndex1=index_01_l leftThumb1=thumb_01_l leftThigh=thigh_l leftShin=calf_l leftFoot=foot_l',
    'leftToe=ball_l',
  ].join(' '),
  rigify: [
    'hips=DEF-spine spine0=DEF-spine.001 spine1=DEF-spine.002 neck0=DEF-spine.003 head=DEF-spine.004',
    'leftShoulder=DEF-shoulder.L leftUpperArm=DEF-upper_arm.L leftForearm=DEF-forearm.L',
    'leftHand=DEF-hand.L leftThigh=DEF-thigh.L leftShin=DEF-shin.L leftFoot=DEF-foot.L',
    'leftToe=DEF-toe.L',
  ].join(' '),
  vrm: [
    'hips=hips spine0=spine spine1=chest spine2=upperChest neck0=neck head=head',
    'leftShoulder=leftShoulder leftUpperArm=leftUpperArm leftForearm=leftLowerArm leftHand=leftHand',
    'leftIndex1=leftIndexProximal leftThumb1=leftThumbMetacarpal leftThigh=leftUpperLeg',
    'leftShin=leftLowerLeg leftFoot=leftFoot leftToe=leftToes',
  ].join(' '),
};
// the source joint each slot takes (CMU names); chain joints between the ends take none
const SLOT_SOURCE = {
  hips: 'Hips',
  head: 'Head',
  headEnd: 'Head_End',
  neck0: 'Neck1',
  leftShoulder: 'LeftShoulder',
  leftUpperArm: 'LeftArm',
  leftForearm: 'LeftForeArm',
  leftHand: 'LeftHand',
  leftIndex1: 'LeftHandIndex1',
  leftThumb1: 'LThumb',
  leftThigh: 'LeftUpLeg',
  leftShin: 'LeftLeg',
  leftFoot: 'LeftFoot',
  leftToe: 'LeftToeBase',
  leftToeEnd: 'LeftToeBase_End',
};

// the fixture rigs (tests/fixtures/rigs, made in Blender), as readRig gives them
const FIXTURE_EXPECTED = {
  mixamo: [
    'hips=mixamorig:Hips spine0=mixamorig:Spine spine1=mixamorig:Spine1 spine2=mixamorig:Spine2',
    'neck0=mixamorig:Neck head=mixamorig:Head headEnd=mixamorig:HeadTop_End',
    'leftShoulder=mixamorig:LeftShoulder leftUpperArm=mixamorig:LeftArm',
    'leftForearm=mixamorig:LeftForeArm leftHand=mixamorig:LeftHand leftThigh=mixamorig:LeftUpLeg',
    'leftShin=mixamorig:LeftLeg leftFoot=mixamorig:LeftFoot leftToe=mixamorig:LeftToeBase',
    'leftToeEnd=mixamorig:LeftToe_End',
  ].join(' '),
  mannequin: [
    'hips=pelvis spine0=spine_01 spine1=spine_02 spine2=spine_03 neck0=neck_01 head=head',
    'leftShoulder=clavicle_l leftUpperArm=upperarm_l leftForearm=lowerarm_l leftHand=hand_l',
    'leftThigh=thigh_l leftShin=calf_l leftFoot=foot_l leftToe=ball_l',
  ].join(' '),
  rigify: [
    'hips=DEF-spine spine0=DEF-spine.001 neck0=DEF-spine.004 head=DEF-spine.006',
    'leftShoulder=DEF-shoulder.L leftUpperArm=DEF-upper_arm.L leftForearm=DEF-forearm.L',
    'leftHand=DEF-hand.L leftThigh=DEF-thigh.L leftShin=DEF-shin.L leftFoot=DEF-foot.L',
    'leftToe=DEF-toe.L',
  ].join(' '),
  vrm: [
    'hips=hips spine0=spine spine1=chest spine2=upperChest neck0=neck head=head',
    'leftShoulder=leftShoulder leftUpperArm=leftUpperArm leftForearm=leftLowerArm leftHand=leftHand',
    'leftIndex1=leftIndexProximal leftThumb1=leftThumbMetacarpal leftThigh=leftUpperLeg',
    'leftShin=leftLowerLeg leftFoot=leftFoot leftToe=leftToes',
  ].join(' '),
};
const fixture = (name, ext = 'glb') =>
  readRig(fs.readFileSync(`${repoRoot}/tests/fixtures/rigs/${name}.${ext}`), { file: `${name}.${ext}` });

const slotsOf = (mapping) =>
  Object.entries(mapping.joints)
    .filter(([, e]) => e.slot)
    .map(([n, e]) => `${e.slot}=${n}`)
    .sort();

function checkSlots(m, expected, label) {
  const want = [
    ...expected.split(' '),
    ...mirror(expected)
      .split(' ')
      .filter((x) => /^right/.test(x)),
  ].sort();
  assert.deepEqual(slotsOf(m), want, label);
  for (const [slot, src] of Object.entries(SLOT_SOURCE)) {
    const e = Object.values(m.joints).find((x) => x.slot === slot);
    if (e) assert.equal(e.source, src, `${label} ${slot}`);
  }
  // the spine chain: its first and last joint map to the capture's (Spine, Spine1), the rest is
  // distributed; a one-joint spine is the chest, where the arms leave (Spine1)
  const spine = Object.values(m.joints).filter((e) => /^spine/.test(e.slot));
  if (spine.length > 1) assert.equal(spine[0].source, 'Spine', label);
  assert.equal(spine[spine.length - 1].source, 'Spine1', label);
  for (const e of spine.slice(1, -1)) assert.equal(e.source, null, label);
  for (const e of Object.values(m.joints)) assert.ok(e.reason, JSON.stringify(e));
}

const TABLE_RIGS = { mixamo: mixamoRig, mannequin: mannequinRig, rigify: rigifyRig, vrm: vrmRig };
for (const [name, make] of Object.entries(TABLE_RIGS)) {
  test(`name rules: every slot of the ${name} rig built in code`, () => {
    checkSlots(autoMap(source, make()), EXPECTED[name], name);
  });
}

for (const name of Object.keys(FIXTURE_EXPECTED)) {
  test(`name rules: every slot of the ${name} fixture (GLB and FBX)`, async () => {
    checkSlots(autoMap(source, await fixture(name)), FIXTURE_EXPECTED[name], `${name}.glb`);
    checkSlots(autoMap(source, await fixture(name, 'fbx')), FIXTURE_EXPECTED[name], `${name}.fbx`);
  });
}

test('name rules: twist and helper bones follow their parent', () => {
  const m = autoMap(source, mannequinRig());
  const helpers = ['upperarm_twist_01_l', 'lowerarm_twist_01_r', 'thigh_twist_01_l', 'calf_twist_01_r', 'ik_foot_root'];
  for (const n of helpers) {
    assert.equal(m.joints[n].source, null, n);
    assert.match(m.joints[n].reason, /follows parent/, n);
  }
  assert.match(m.joints.root.reason, /above the hips/);
});

test('the capture skeleton maps onto itself joint for joint', () => {
  const m = autoMap(source, rigFromCharacter(source));
  for (const j of source.joints) assert.equal(m.joints[j.name].source, j.name, j.name);
  assert.deepEqual(
    Array.from(validateMapping(m, source, rigFromCharacter(source))),
    source.joints.map((_, i) => i),
  );
});

test('topology fallback: names stripped (and the rig facing -Z), the same slots', async () => {
  const rigs = [mixamoRig(), mannequinRig(), await fixture('mixamo'), await fixture('mannequin'), await fixture('vrm')];
  for (const [rig, strip] of rigs.flatMap((r) => [
    [r, stripNames],
    [r, turnedStripped],
  ])) {
    const named = autoMap(source, rig),
      stripped = autoMap(source, strip(rig));
    const byIndex = (m) => Object.values(m.joints).map((e) => e.source);
    const namedSrc = byIndex(named),
      strippedSrc = byIndex(stripped);
    let compared = 0;
    Object.values(named.joints).forEach((e, i) => {
      // the slots the skeleton itself says: trunk and limbs (not fingers and tips, which need names)
      if (!e.slot || /Index|Thumb|End$/.test(e.slot)) return;
      assert.equal(strippedSrc[i], namedSrc[i], `${rig.name} joint ${i} (${e.slot})`);
      if (strippedSrc[i]) assert.match(Object.values(stripped.joints)[i].reason, /topology/);
      compared++;
    });
    assert.ok(compared >= 20, `${compared} slots compared`);
  }
});

test('a non-humanoid target is refused, naming what is missing', async () => {
  const snake = makeRig('snake', [
    ['a', null, [0, 0.1, 0]],
    ['b', 'a', [0, 0.1, 0.5]],
    ['c', 'b', [0, 0.1, 1]],
  ]);
  assert.throws(
    () => autoMap(source, snake),
    /the target snake is not a humanoid skeleton: found no hips, spine, head, leftThigh.*two leg chains/,
  );
  const oneLeg = mixamoRig();
  oneLeg.joints = oneLeg.joints.filter((j) => !/Right(UpLeg|Leg|Foot|Toe)/.test(j.name));
  const keep = new Map(mixamoRig().joints.map((j, i) => [i, j.name]));
  const idx = new Map(oneLeg.joints.map((j, i) => [j.name, i]));
  oneLeg.joints = oneLeg.joints.map((j) => ({ ...j, parent: j.parent < 0 ? -1 : idx.get(keep.get(j.parent)) }));
  assert.throws(() => autoMap(source, oneLeg), /not a humanoid skeleton: found no .*rightThigh/);
  assert.throws(() => autoMap(source, { name: 'empty', joints: [] }), /no skeleton/);
  const snakeFixture = await fixture('snake');
  assert.throws(() => autoMap(source, snakeFixture), /the target snake is not a humanoid skeleton: found no hips/);
  for (const ext of ['glb', 'fbx']) {
    // four legs and a tail: legs, but no arms and hands
    const quadruped = await fixture('quadruped', ext);
    assert.throws(
      () => autoMap(source, quadruped),
      /the target quadruped is not a humanoid skeleton: found no .*leftHand/,
    );
  }
});

test('validateMapping names joints that do not exist and reversed pairs', () => {
  const rig = mixamoRig();
  const m = autoMap(source, rig);
  assert.equal(validateMapping(m, source, rig).length, rig.joints.length);
  const bad = structuredClone(m);
  bad.joints['mixamorig:Tail'] = { source: 'Hips' };
  bad.joints['mixamorig:LeftArm'].source = 'LeftWing';
  assert.throws(
    () => validateMapping(bad, source, rig),
    (e) => /no target joint 'mixamorig:Tail'/.test(e.message) && /no source joint 'LeftWing'/.test(e.message),
  );
  const swapped = structuredClone(m);
  swapped.joints['mixamorig:LeftArm'].source = 'LeftHand';
  swapped.joints['mixamorig:LeftHand'].source = 'LeftArm';
  assert.throws(() => validateMapping(swapped, source, rig), /is not above/);
  const rootless = structuredClone(m);
  rootless.joints['mixamorig:Hips'].source = null;
  assert.throws(() => validateMapping(rootless, source, rig), /source root 'Hips'/);
});

test('side conventions: Left, L_, .L, _l, l_ and camelCase, and names without a side', () => {
  const left = [
    'LeftArm',
    'L_Arm',
    'upper_arm.L',
    'upperarm_l',
    'l_arm',
    'leftUpperArm',
    'LThumb',
    'Arm_L',
    'arm.l',
    'J_Bip_L_UpperArm',
    'mixamorig:LeftArm',
    'DEF-upper_arm.L',
    'Bip01 L UpperArm',
  ];
  for (const n of left) {
    assert.equal(splitSide(n).side, 'left', n);
    const right = n
      .replace(/Left/, 'Right')
      .replace(/left/, 'right')
      .replace(/\bL\b|(?<=_)L|L(?=[_A-Z])|(?<=\.)L/, 'R')
      .replace(/_l$|\.l$|^l_/, (m) => m.replace('l', 'r'));
    assert.equal(splitSide(right).side, 'right', right);
  }
  for (const n of ['LowerBack', 'Lower_Leg', 'pelvis', 'spine_01', 'Head', 'neck']) {
    assert.equal(splitSide(n).side, null, n);
  }
  assert.equal(splitSide('upper_arm.L').base, 'upperarm');
  assert.equal(splitSide('mixamorig:LeftHandIndex1').base, 'handindex1');
});

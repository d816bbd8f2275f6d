// readRig on a BVH: the rest pose is the first frame, not the offsets. mixamo-apose.bvh has
// the mixamo design's T-pose in its offsets (centimetres) and turns both upper arms 45 degrees
// down in frame 1 (scripts/blender/write_bvh.py); frame 2 also bends the elbows.
//   node --test core/test/rig-bvh.test.js

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { Matrix4, Quaternion, Vector3 } from 'three';
import { readRig } from '../rig/read-rig.js';

const DIR = fileURLToPath(new URL('../../tests/fixtures/rigs/', import.meta.url));
const DESIGN = JSON.parse(readFileSync(DIR + 'rigs.json', 'utf8')).mixamo;
const MM = 0.001;
const load = () => readRig(new Uint8Array(readFileSync(DIR + 'mixamo-apose.bvh')), { file: 'mixamo-apose.bvh' });
const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

/** Where the design's joints are once each upper arm turns 45 degrees down about its own joint. */
function expectedAPose() {
  const heads = new Map(DESIGN.joints.map((j) => [j.name, j.head]));
  const parent = new Map(DESIGN.joints.map((j) => [j.name, j.parent]));
  const below = (name, arm) => {
    for (let n = name; n; n = parent.get(n)) if (n === arm) return true;
    return false;
  };
  const out = new Map(heads);
  for (const [arm, sign] of [
    ['mixamorig:LeftArm', -1],
    ['mixamorig:RightArm', 1],
  ]) {
    const o = heads.get(arm),
      c = Math.SQRT1_2,
      s = sign * Math.SQRT1_2;
    for (const [name, p] of heads) {
      if (name === arm || !below(name, arm)) continue;
      const x = p[0] - o[0],
        y = p[1] - o[1];
      out.set(name, [o[0] + c * x - s * y, o[1] + s * x + c * y, p[2]]);
    }
  }
  return out;
}

test("mixamo-apose.bvh: the rest pose is frame 1 (A-pose arms), in metres, with the design's names", async () => {
  const rig = await load();
  assert.equal(rig.source.format, 'bvh');
  assert.equal(rig.mesh, null);
  assert.deepEqual(rig.warnings, []);
  const expected = expectedAPose();
  const bones = rig.joints.filter((j) => !j.isEndSite);
  assert.deepEqual(bones.map((j) => j.name).sort(), [...expected.keys()].sort());
  for (const j of bones) {
    const err = dist(j.restWorld.position, expected.get(j.name));
    assert.ok(err < MM, `${j.name} is ${(err * 1000).toFixed(2)} mm from where the A-pose puts it`);
    const p = DESIGN.joints.find((d) => d.name === j.name).parent;
    assert.equal(j.parent < 0 ? null : rig.joints[j.parent].name, p);
  }
  const hand = rig.joints.find((j) => j.name === 'mixamorig:LeftHand').restWorld.position;
  const arm = rig.joints.find((j) => j.name === 'mixamorig:LeftArm').restWorld.position;
  assert.ok(arm[1] - hand[1] > 0.3, 'the hand hangs well below the shoulder');
});

test('mixamo-apose.bvh: End Sites are joints of their own, marked, at the bone tips', async () => {
  const rig = await load();
  const ends = rig.joints.filter((j) => j.isEndSite);
  assert.deepEqual(ends.map((j) => j.name).sort(), [
    'mixamorig:HeadTop_End_End',
    'mixamorig:LeftHand_End',
    'mixamorig:LeftToe_End_End',
    'mixamorig:RightHand_End',
    'mixamorig:RightToe_End_End',
  ]);
  const top = ends.find((j) => j.name === 'mixamorig:HeadTop_End_End');
  const design = DESIGN.joints.find((d) => d.name === 'mixamorig:HeadTop_End');
  assert.ok(dist(top.restWorld.position, design.tail) < MM);
});

test('mixamo-apose.bvh: restLocal composes to restWorld and the arm frames are turned 45 degrees', async () => {
  const rig = await load();
  const world = [];
  rig.joints.forEach((j, i) => {
    const local = new Matrix4().compose(
      new Vector3(...j.restLocal.position),
      new Quaternion(...j.restLocal.quaternion),
      new Vector3(1, 1, 1),
    );
    world[i] = j.parent < 0 ? local : world[j.parent].clone().multiply(local);
    const p = new Vector3(),
      q = new Quaternion(),
      s = new Vector3();
    world[i].decompose(p, q, s);
    assert.ok(dist(p.toArray(), j.restWorld.position) < 1e-9, j.name);
    assert.ok(Math.abs(Math.abs(q.dot(new Quaternion(...j.restWorld.quaternion))) - 1) < 1e-9, j.name);
  });
  const hand = new Quaternion(...rig.joints.find((j) => j.name === 'mixamorig:LeftHand').restWorld.quaternion);
  const down = new Quaternion().setFromAxisAngle(new Vector3(0, 0, 1), -Math.PI / 4);
  assert.ok(Math.abs(Math.abs(hand.dot(down)) - 1) < 1e-9, 'the left hand frame is turned 45 degrees about +Z');
});

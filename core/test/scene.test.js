import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { parseBVH } from '../formats/bvh.js';
import { readClipFile } from '../formats/read-clip.js';
import { FormatError, UnsupportedFormatError } from '../formats/errors.js';
import { axisRotation, matrixToEuler, mul3 } from '../scene/rotation.js';
import { endSiteCount, jointCount, makeScene, uniqueCharacterNames } from '../scene/scene.js';
import { sceneVertices } from '../scene/vertices.js';
import { detectUnitMeters } from '../scene/units.js';
import { cmuTakes } from '../../tests/data-dir.js';

test('Euler angles round-trip through matrices in all six orders', () => {
  let seed = 7;
  const rnd = () => ((seed = (seed * 16807) % 2147483647) / 2147483647) * 340 - 170;
  for (const order of ['XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX']) {
    for (let n = 0; n < 50; n++) {
      const ang = [rnd(), rnd() / 2, rnd()];
      const m = mul3(
        mul3(axisRotation(order[0], ang[0]), axisRotation(order[1], ang[1])),
        axisRotation(order[2], ang[2]),
      );
      const back = matrixToEuler(m, order);
      const m2 = mul3(
        mul3(axisRotation(order[0], back[0]), axisRotation(order[1], back[1])),
        axisRotation(order[2], back[2]),
      );
      for (let k = 0; k < 9; k++) assert.ok(Math.abs(m[k] - m2[k]) < 1e-9, `${order} ${ang}`);
    }
  }
});

const [takeA, takeB] = cmuTakes()[0];

test('a CMU take opens as one scene of two characters in one world frame', () => {
  const a = parseBVH(fs.readFileSync(takeA, 'utf8'), { file: path.basename(takeA) });
  const b = parseBVH(fs.readFileSync(takeB, 'utf8'), { file: path.basename(takeB) });
  const scene = makeScene([a, b]);
  assert.equal(scene.characters.length, 2);
  assert.ok(Math.abs(scene.fps - 120) < 0.1, `CMU takes run at 120 fps, got ${scene.fps}`);
  const v = sceneVertices(scene);
  // CMU: 38 joints each; Hips+L/RHipJoint+LowerBack, Spine1+Neck+L/RShoulder, hand+finger base+thumb merge
  assert.ok(v.count >= 40 && v.count <= 56, `vertex count ${v.count}`);
  assert.equal(v.firstVertex[1], v.count / 2);
  const p = v.positionsAt(0);
  for (let i = 0; i < v.count; i++) {
    for (let j = i + 1; j < v.count; j++) {
      const d = Math.hypot(p[3 * i] - p[3 * j], p[3 * i + 1] - p[3 * j + 1], p[3 * i + 2] - p[3 * j + 2]);
      if (v.characterOf[i] === v.characterOf[j]) assert.ok(d > 1e-6, `merged vertices are distinct points (${i},${j})`);
    }
  }
  // people stand on the floor and are human-sized in metres
  let minY = Infinity,
    maxY = -Infinity;
  for (let i = 0; i < v.count; i++) {
    minY = Math.min(minY, p[3 * i + 1]);
    maxY = Math.max(maxY, p[3 * i + 1]);
  }
  assert.ok(minY > -0.1 && minY < 0.15, `feet near the floor: ${minY}`);
  assert.ok(maxY > 1.4 && maxY < 2.1, `heads at human height: ${maxY}`);
  assert.ok(v.bones.length >= 2 * 20, `bones ${v.bones.length}`);
  for (const bone of v.bones) assert.equal(v.characterOf[bone.a], v.characterOf[bone.b]);
});

test('units: metres, centimetres and CMU units are told apart by size', () => {
  const mk = (h) => ({
    channelCount: 0,
    joints: [
      { name: 'a', parent: -1, offset: [0, 0, 0], channels: [], channelOffset: 0, isEndSite: false },
      { name: 'b', parent: 0, offset: [0, h, 0], channels: [], channelOffset: 0, isEndSite: true },
    ],
  });
  assert.equal(detectUnitMeters(mk(1.75)), 1);
  assert.equal(detectUnitMeters(mk(175)), 0.01);
  assert.equal(detectUnitMeters(mk(1750)), 0.001);
  assert.ok(Math.abs(detectUnitMeters(mk(31)) - 0.0254 / 0.45) < 1e-12);
  assert.equal(detectUnitMeters(mk(68)), 0.0254);
});

test('readClipFile: BVH bytes give a scene; other types and binary junk are refused clearly', async () => {
  const bytes = fs.readFileSync(takeA);
  const scene = await readClipFile(bytes, path.basename(takeA));
  assert.equal(scene.characters.length, 1);
  await assert.rejects(readClipFile(bytes, 'notes.txt'), UnsupportedFormatError);
  const junk = new Uint8Array(4096).map((_, i) => (i * 7919) % 256);
  await assert.rejects(readClipFile(junk, 'junk.bvh'), FormatError);
  await assert.rejects(
    readClipFile(new TextEncoder().encode('HIERARCHY\nROOT'), 'short.bvh'),
    /short\.bvh:\d+: expected/,
  );
});

test('jointCount: the joints with channels, End Sites counted apart (CMU: 31 and 7)', () => {
  const a = parseBVH(fs.readFileSync(takeA, 'utf8'), { file: path.basename(takeA) });
  assert.equal(a.joints.length, 38);
  assert.equal(jointCount(a), 31);
  assert.equal(endSiteCount(a), 7);
});

test('uniqueCharacterNames: a repeated name gets -2, -3 in order; distinct names stay', () => {
  const chars = ['A', 'B', 'A', 'A', 'A-2'].map((name) => ({ name }));
  assert.equal(uniqueCharacterNames(chars), chars, 'renames in place');
  assert.deepEqual(
    chars.map((c) => c.name),
    ['A', 'B', 'A-2', 'A-3', 'A-2-2'],
  );
});

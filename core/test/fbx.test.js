// FBX reader tests: fixtures made by scripts/make-fbx-fixtures.sh (Blender 3.4 from the demo
// BVH) and the hand-written ASCII fixture (tests/fixtures/fbx/README.md).
//   node --test core/test/fbx.test.js

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { parseFBX, listFBXTakes } from '../formats/fbx.js';
import { parseBVH } from '../formats/bvh.js';
import { FormatError } from '../formats/errors.js';
import { characterPositionsMeters, forwardKinematics } from '../scene/fk.js';

const DIR = fileURLToPath(new URL('../../tests/fixtures/fbx/', import.meta.url));
const bytes = (name) => new Uint8Array(readFileSync(DIR + name));
const bvh = (name) => parseBVH(readFileSync(DIR + name, 'utf8'), { file: name, keepRestFrame: true });
const MM = 0.001;

/**
 * Largest distance (m) between every BVH joint and the FBX joint of the same name, on every
 * frame. BVH End Sites are '<joint>_End'; Blender writes them as '<joint>_end' leaf bones,
 * which the reader turns back into End Sites named '<joint>_End'. frameOf maps FBX frames to
 * BVH frames (a reversed take).
 */
function maxError(source, character, frameOf = (f) => f) {
  assert.equal(character.frameCount, source.frameCount, 'frame count');
  const index = new Map(character.joints.map((j, i) => [j.name, i]));
  for (const j of source.joints) assert.ok(index.has(j.name), `joint ${j.name} is in the FBX`);
  const a = characterPositionsMeters(source),
    b = characterPositionsMeters(character);
  const JA = source.joints.length,
    JB = character.joints.length;
  let max = 0;
  for (let f = 0; f < character.frameCount; f++) {
    const g = frameOf(f);
    source.joints.forEach((j, i) => {
      const k = index.get(j.name);
      const d = Math.hypot(
        a[(g * JA + i) * 3] - b[(f * JB + k) * 3],
        a[(g * JA + i) * 3 + 1] - b[(f * JB + k) * 3 + 1],
        a[(g * JA + i) * 3 + 2] - b[(f * JB + k) * 3 + 2],
      );
      max = Math.max(max, d);
    });
  }
  return max;
}

function sameHierarchy(source, character) {
  const name = (c, i) => (i < 0 ? null : c.joints[i].name);
  const byName = new Map(character.joints.map((j) => [j.name, j]));
  for (const j of source.joints) {
    const k = byName.get(j.name);
    assert.equal(name(character, k.parent), name(source, j.parent), `parent of ${j.name}`);
    assert.equal(k.isEndSite, j.isEndSite, `${j.name} is an End Site`);
  }
  assert.equal(character.joints.length, source.joints.length, 'no joints beyond the BVH ones');
}

test('one character (Blender, metres with UnitScaleFactor 100): every joint within 1 mm on every frame', () => {
  const source = bvh('demo-lead.bvh');
  const r = parseFBX(bytes('demo-lead.fbx'), { file: 'demo-lead.fbx' });
  assert.deepEqual(r.takes, ['Scene']);
  assert.equal(r.fps, 30);
  assert.equal(r.characters.length, 1);
  const [c] = r.characters;
  assert.equal(c.name, 'demo-lead');
  assert.deepEqual(c.source, { file: 'demo-lead.fbx', format: 'fbx' });
  assert.equal(c.unitMeters, 1);
  assert.ok(Math.abs(c.frameTime - 1 / 30) < 1e-12);
  sameHierarchy(source, c);
  assert.deepEqual(c.joints[0].channels, [
    'Xposition',
    'Yposition',
    'Zposition',
    'Zrotation',
    'Yrotation',
    'Xrotation',
  ]);
  for (const j of c.joints.slice(1))
    assert.deepEqual(j.channels, j.isEndSite ? [] : ['Zrotation', 'Yrotation', 'Xrotation']);
  assert.equal(c.motion.length, c.frameCount * c.channelCount);
  assert.ok(maxError(source, c) < MM, `max error ${maxError(source, c)} m`);
});

test('two armatures with the same bone names (centimetres, UnitScaleFactor 1) give two characters', () => {
  const file = bytes('demo-duet.fbx');
  const copy = file.slice();
  const r = parseFBX(file, { file: 'demo-duet.fbx' });
  assert.deepEqual(file, copy, "the caller's bytes are left alone (names are made unique in a copy)");
  assert.equal(r.characters.length, 2);
  const byName = new Map(r.characters.map((c) => [c.name, c]));
  assert.deepEqual([...byName.keys()].sort(), ['demo-follow', 'demo-lead']);
  for (const name of ['demo-lead', 'demo-follow']) {
    const c = byName.get(name);
    assert.equal(c.unitMeters, 0.01);
    const source = bvh(`${name}.bvh`);
    sameHierarchy(source, c);
    const err = maxError(source, c);
    assert.ok(err < MM, `${name}: max error ${err} m`);
  }
});

test('Z-up FBX with two takes: takes listed, first by default, either chosen by name or index', () => {
  const file = bytes('demo-lead-takes-zup.fbx');
  const takes = listFBXTakes(file);
  assert.equal(takes.length, 2);
  assert.ok(takes[1].endsWith('_reversed'), takes.join(', '));
  const source = bvh('demo-lead.bvh');
  const first = parseFBX(file, { file: 'zup.fbx' });
  assert.deepEqual(first.takes, takes);
  assert.equal(first.take, takes[0]);
  assert.ok(maxError(source, first.characters[0]) < MM, 'take 1 matches the BVH');
  const n = source.frameCount;
  for (const take of [1, takes[1]]) {
    const back = parseFBX(file, { file: 'zup.fbx', take });
    assert.equal(back.take, takes[1]);
    const err = maxError(source, back.characters[0], (f) => n - 1 - f);
    assert.ok(err < MM, `reversed take: max error ${err} m`);
  }
  assert.throws(
    () => parseFBX(file, { file: 'zup.fbx', take: 'Nope' }),
    (e) => e instanceof FormatError && /no take "Nope"/.test(e.message) && e.message.includes(takes[0]),
  );
});

test('sampling at another frame rate', () => {
  const r = parseFBX(bytes('demo-lead.fbx'), { fps: 15 });
  assert.equal(r.fps, 15);
  const c = r.characters[0];
  assert.equal(c.frameCount, 30); // 59 frames of 1/30 s at 15 fps, both ends kept
  const source = bvh('demo-lead.bvh');
  const a = characterPositionsMeters(source),
    b = characterPositionsMeters(c);
  const J = source.joints.length;
  // frame f at 15 fps is BVH frame 2f; the Hips are joint 0 in both
  for (const f of [0, 7, 29]) {
    const d = Math.hypot(...[0, 1, 2].map((k) => a[2 * f * J * 3 + k] - b[f * c.joints.length * 3 + k]));
    assert.ok(d < MM, `frame ${f}: ${d} m`);
  }
});

test('hand-written ASCII FBX (Z up, inches, 24 fps, camera and Null ignored): positions as worked out by hand', () => {
  const r = parseFBX(bytes('two-bone-ascii.fbx'), { file: 'two-bone-ascii.fbx' });
  assert.deepEqual(r.takes, ['Walk']);
  assert.equal(r.fps, 24);
  assert.equal(r.characters.length, 1);
  const [c] = r.characters;
  assert.equal(c.name, 'Rig');
  assert.equal(c.unitMeters, 0.0254);
  assert.deepEqual(
    c.joints.map((j) => [j.name, j.parent, j.isEndSite]),
    [
      ['Hip', -1, false],
      ['Knee', 0, false],
      ['Knee_End', 1, true],
    ],
  );
  assert.equal(c.frameCount, 5);
  // In the file (Z up, inches): Hip at (4f, 0, 40) turning 22.5f degrees about Z; Knee 10 along
  // the Hip's X, turning -15f degrees about its Y; the end 16 down the Knee's -Z. Y up is
  // (x, z, -y) of the file's (x, y, z).
  const rad = Math.PI / 180;
  for (let f = 0; f < 5; f++) {
    const a = 22.5 * f * rad,
      b = -15 * f * rad;
    const hip = [4 * f, 0, 40];
    const knee = [hip[0] + 10 * Math.cos(a), hip[1] + 10 * Math.sin(a), hip[2]];
    const e = [-16 * Math.sin(b), 0, -16 * Math.cos(b)]; // Ry(b) (0, 0, -16)
    const end = [knee[0] + Math.cos(a) * e[0], knee[1] + Math.sin(a) * e[0], knee[2] + e[2]];
    const expected = [hip, knee, end].flatMap(([x, y, z]) => [x, z, -y]);
    const got = forwardKinematics(c, f);
    for (let k = 0; k < 9; k++)
      assert.ok(
        Math.abs(got[k] - expected[k]) * c.unitMeters < 1e-5,
        `frame ${f} value ${k}: ${got[k]} vs ${expected[k]}`,
      );
  }
});

test('the same bytes work as an ArrayBuffer, a Uint8Array and a Node Buffer', () => {
  const buf = readFileSync(DIR + 'two-bone-ascii.fbx');
  const ab = buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength);
  const m = (r) => Array.from(r.characters[0].motion);
  assert.deepEqual(m(parseFBX(ab)), m(parseFBX(buf)));
  assert.deepEqual(m(parseFBX(new Uint8Array(ab))), m(parseFBX(buf)));
});

test('errors: not an FBX, no skeleton, no animation', () => {
  const isFormatError = (re) => (e) => e instanceof FormatError && re.test(e.message);
  assert.throws(
    () => parseFBX(bytes('demo-lead.bvh'), { file: 'demo-lead.bvh' }),
    isFormatError(/^demo-lead\.bvh: not an FBX file/),
  );
  assert.throws(() => parseFBX(new Uint8Array(0), { file: 'empty.fbx' }), isFormatError(/not an FBX file/));
  assert.throws(
    () => parseFBX(new TextEncoder().encode('hello\nworld\n'), { file: 'x.fbx' }),
    isFormatError(/not an FBX file/),
  );
  assert.throws(
    () => parseFBX(bytes('no-skeleton.fbx'), { file: 'no-skeleton.fbx' }),
    isFormatError(/^no-skeleton\.fbx: the FBX has no skeleton/),
  );
  assert.throws(
    () => parseFBX(bytes('no-animation.fbx'), { file: 'no-animation.fbx' }),
    isFormatError(/^no-animation\.fbx: the FBX has no animation/),
  );
  assert.deepEqual(listFBXTakes(bytes('no-animation.fbx')), []);
  // a binary FBX cut short is a FormatError too, not a RangeError
  const cut = bytes('demo-lead.fbx').slice(0, 20000);
  assert.throws(
    () => parseFBX(cut, { file: 'cut.fbx' }),
    (e) => e instanceof FormatError && /^cut\.fbx: /.test(e.message),
  );
});

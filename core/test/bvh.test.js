import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { parseBVH, writeBVH } from '../formats/bvh.js';
import { FormatError } from '../formats/errors.js';
import { forwardKinematics } from '../scene/fk.js';
import { cmuFiles, cmuTakes } from '../../tests/data-dir.js';

const files = cmuFiles();

test('the CMU folder has takes to test on', () => {
  assert.ok(files.length >= 2, `found ${files.length} BVH files`);
  assert.ok(cmuTakes().length >= 1);
});

for (const file of files) {
  test(`${path.basename(file)}: reads, writes and reads again with the same world positions`, () => {
    const text = fs.readFileSync(file, 'utf8');
    const a = parseBVH(text, { file: path.basename(file) });
    assert.ok(a.joints.length >= 30, 'joints');
    assert.equal(a.joints.filter((j) => j.isEndSite).length, 7, 'CMU files have 7 End Sites');
    assert.ok(a.restFrame, 'the T-pose calibration frame is detected');
    const declared = Number(/Frames:\s*(\d+)/.exec(text)[1]);
    assert.equal(a.frameCount, declared - 1, 'rest frame left out of the motion');
    assert.ok(Math.abs(a.unitMeters - 0.0254 / 0.45) < 1e-9, `CMU unit detected, got ${a.unitMeters}`);
    const b = parseBVH(writeBVH(a), { file: 'rewritten.bvh' });
    assert.equal(b.frameCount, a.frameCount);
    assert.deepEqual(
      b.joints.map((j) => j.name),
      a.joints.map((j) => j.name),
    );
    assert.deepEqual(
      b.joints.map((j) => j.channels.join()),
      a.joints.map((j) => j.channels.join()),
    );
    let worst = 0;
    const pa = new Float64Array(3 * a.joints.length),
      pb = new Float64Array(3 * a.joints.length);
    for (let f = 0; f < a.frameCount; f++) {
      forwardKinematics(a, f, pa);
      forwardKinematics(b, f, pb);
      let scale = 0;
      for (let k = 0; k < pa.length; k++) scale = Math.max(scale, Math.abs(pa[k]));
      for (let k = 0; k < pa.length; k++) worst = Math.max(worst, Math.abs(pa[k] - pb[k]) / scale);
    }
    assert.ok(worst < 1e-6, `worst relative difference ${worst}`);
  });
}

test('keepRestFrame keeps the T-pose as frame 0', () => {
  const text = fs.readFileSync(files[0], 'utf8');
  const a = parseBVH(text, { keepRestFrame: true });
  assert.equal(a.restFrame, null);
  assert.equal(a.frameCount, Number(/Frames:\s*(\d+)/.exec(text)[1]));
});

test('per-joint channel orders are honoured', () => {
  const bvh = (order) =>
    [
      'HIERARCHY',
      'ROOT A',
      '{',
      'OFFSET 0 0 0',
      `CHANNELS 6 Xposition Yposition Zposition ${order}`,
      'JOINT B',
      '{',
      'OFFSET 0 1 0',
      'CHANNELS 3 Xrotation Yrotation Zrotation',
      'End Site',
      '{',
      'OFFSET 1 0 0',
      '}',
      '}',
      '}',
      'MOTION',
      'Frames: 1',
      'Frame Time: 0.1',
      '0 0 0 90 0 0 0 90 0',
      '',
    ].join('\n');
  const zyx = parseBVH(bvh('Zrotation Yrotation Xrotation'));
  const xyz = parseBVH(bvh('Xrotation Yrotation Zrotation'));
  const p1 = forwardKinematics(zyx, 0),
    p2 = forwardKinematics(xyz, 0);
  // root rotated 90 deg about its first axis: Z for zyx, X for xyz -> B lands at different places
  assert.ok(
    Math.abs(p1[3] - -1) < 1e-12 && Math.abs(p1[4]) < 1e-12,
    `Rz(90) * (0,1,0) = (-1,0,0), got ${p1.slice(3, 6)}`,
  );
  assert.ok(Math.abs(p2[5] - 1) < 1e-12, `Rx(90) * (0,1,0) = (0,0,1), got ${p2.slice(3, 6)}`);
  // B's own Yrotation 90 turns its End Site (1,0,0) to (0,0,-1) before the root rotation
  assert.ok(
    Math.abs(p1[6] - p1[3]) < 1e-12 && Math.abs(p1[7] - p1[4]) < 1e-12 && Math.abs(p1[8] - (p1[5] - 1)) < 1e-12,
  );
});

// a root with two channels, up to its motion's frame count (line 8 is the first line after it)
const HIPS_XY = 'HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 2 Xrotation Yrotation\n}\nMOTION\n';
const MALFORMED = [
  ['empty file', '', /expected 'HIERARCHY', found end of file/, 1],
  ['missing brace', 'HIERARCHY\nROOT Hips\nOFFSET 0 0 0\n', /expected '\{', found 'OFFSET'/, 3],
  [
    'bad offset',
    'HIERARCHY\nROOT Hips\n{\nOFFSET 0 x 0\n',
    /expected an OFFSET y value \(a decimal number\), found 'x'/,
    4,
  ],
  [
    'bad channel',
    'HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 1 Wrotation\n}\nMOTION\n',
    /expected a channel name/,
    5,
  ],
  [
    'no motion',
    'HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\n',
    /expected 'MOTION', found end of file/,
    7,
  ],
  [
    'truncated frames',
    `${HIPS_XY}Frames: 3\nFrame Time: 0.1\n1 2\n3 4\n`,
    /Frames: 3, but the motion has 2 frame lines/,
    8,
  ],
  [
    'short line',
    `${HIPS_XY}Frames: 2\nFrame Time: 0.1\n1\n2 3\n4\n`,
    /expected 2 values on this frame line, found 1/,
    10,
  ],
  [
    'not a number',
    `${HIPS_XY}Frames: 1\nFrame Time: 0.1\n1 abc\n`,
    /expected a number \(frame 1, channel 2 of 2: Yrotation of Hips\), found 'abc'/,
    10,
  ],
  [
    'bad frame time',
    'HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: -1\n0\n',
    /expected a frame time in seconds from 0.001 to 1, found '-1'/,
    9,
  ],
  [
    'extra data',
    'HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0\n5\n',
    /Frames: 1, but the motion has more frame lines \(line 11 on\)/,
    11,
  ],
];
for (const [what, text, message, line] of MALFORMED) {
  test(`malformed BVH (${what}) names the line and what was expected`, () => {
    assert.throws(
      () => parseBVH(text, { file: 'bad.bvh' }),
      (e) => {
        assert.ok(e instanceof FormatError, `a FormatError, got ${e?.name}: ${e?.message}`);
        assert.match(e.message, message);
        assert.equal(e.line, line, e.message);
        assert.equal(e.file, 'bad.bvh');
        return true;
      },
    );
  });
}

test('a truncated CMU file fails with a labelled error, not a crash', () => {
  const text = fs.readFileSync(files[0], 'utf8');
  for (const cut of [100, 2000, 9000, Math.floor(text.length * 0.7)]) {
    assert.throws(() => parseBVH(text.slice(0, cut), { file: 'cut.bvh' }), FormatError);
  }
});

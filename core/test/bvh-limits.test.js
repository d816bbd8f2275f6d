// The BVH reader's bounds (core/formats/limits.js): every value outside them is a FormatError
// naming the file, the line and the field, never a crash, an overflow or a silent oddity.
import test from 'node:test';
import assert from 'node:assert/strict';
import { parseBVH } from '../formats/bvh.js';
import { FormatError } from '../formats/errors.js';
import { LIMITS } from '../formats/limits.js';
import { strictDecimal } from '../formats/text-scan.js';

const HEAD = 'HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 2 Xposition Yrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n';
const clip = ({ offset = '0 0 0', frames = 2, frameTime = '0.01', lines = ['1 2', '3 4'] } = {}) =>
  HEAD.replace('OFFSET 0 0 0', `OFFSET ${offset}`) +
  `MOTION\nFrames: ${frames}\nFrame Time: ${frameTime}\n${lines.join('\n')}\n`;

function refused(text, message, line) {
  assert.throws(
    () => parseBVH(text, { file: 'bad.bvh' }),
    (e) => {
      assert.ok(e instanceof FormatError, `a FormatError, got ${e?.name}: ${e?.message}`);
      assert.equal(e.file, 'bad.bvh');
      assert.match(e.message, message);
      if (line !== undefined) assert.equal(e.line, line, e.message);
      return true;
    },
  );
}

test('the frame time is between 1/1000 s and 1 s', () => {
  refused(clip({ frameTime: '1e300' }), /frame time in seconds from 0.001 to 1, found '1e300'/, 13);
  refused(clip({ frameTime: '1e-300' }), /frame time .* found '1e-300'/, 13);
  refused(clip({ frameTime: '0' }), /frame time/, 13);
  refused(clip({ frameTime: '2' }), /frame time/, 13);
  assert.equal(parseBVH(clip({ frameTime: '0.001' })).frameTime, 0.001);
  assert.equal(parseBVH(clip({ frameTime: '1' })).frameTime, 1);
});

test('numbers have a strict decimal syntax: hex, nan, infinity and the like are refused', () => {
  refused(clip({ offset: '0x10 0 0' }), /OFFSET x value \(a decimal number\), found '0x10'/, 4);
  refused(
    clip({ lines: ['1 0x10', '3 4'] }),
    /a number \(frame 1, channel 2 of 2: Yrotation of Hips\), found '0x10'/,
    14,
  );
  for (const bad of ['nan', 'NaN', 'Infinity', '-Infinity', '1e', '.', '-', '1.2.3', '1_0', '1,5', '0b1', '+-1']) {
    refused(clip({ lines: [`1 ${bad}`, '3 4'] }), /expected a number/, 14);
  }
  const ok = parseBVH(clip({ lines: ['+.5 -3.', '1E2 -0.25e-1'] }));
  assert.deepEqual(Array.from(ok.motion), [0.5, -3, 100, -0.025]);
});

test('offsets and channel values are finite and within the stated bound', () => {
  const bound = LIMITS.maxAbsValue;
  refused(clip({ offset: '1e308 0 0' }), new RegExp(`OFFSET x value from -${bound} to ${bound}, found '1e308'`), 4);
  refused(clip({ offset: '0 1e400 0' }), /OFFSET y value from/, 4);
  refused(
    clip({ lines: ['1 2', '1e308 4'] }),
    /a value from -1000000 to 1000000 \(frame 2, channel 1 of 2: Xposition of Hips\), found '1e308'/,
    15,
  );
  refused(clip({ lines: ['1 2', '3 -1e7'] }), /frame 2, channel 2 of 2/, 15);
});

test('the frame count matches the motion lines and is bounded before anything is allocated', () => {
  refused(clip({ frames: 1000000000 }), new RegExp(`more than the limit of ${LIMITS.maxFrames}`), 12);
  refused(clip({ frames: 300000 }), /Frames: 300000, but the motion has 2 frame lines/, 12);
  refused(clip({ frames: 3 }), /Frames: 3, but the motion has 2 frame lines/, 12);
  refused(clip({ frames: 1 }), /Frames: 1, but the motion has more frame lines \(line 15 on\)/);
  refused(clip({ frames: '1e9' }), /frame count after Frames:, found '1e9'/, 12);
  refused(
    clip({ frames: 4000, frameTime: '1' }),
    new RegExp(`4000 s, more than the limit of ${LIMITS.maxSeconds} s`),
    12,
  );
  refused(clip({ lines: ['1 2 3', '4 5'] }), /expected 2 values on this frame line, found 3/, 14);
  refused(clip({ lines: ['1', '4 5'] }), /expected 2 values on this frame line, found 1/, 14);
  refused(clip({ lines: ['1 2 3 4'] }), /expected 2 values on this frame line, found 4/, 14);
  // blank lines between and after frames are not frames
  assert.equal(parseBVH(clip({ lines: ['1 2', '', '3 4', '', ''] })).frameCount, 2);
});

test('a 10,000-deep hierarchy is a clear error at the depth limit, not a stack overflow', () => {
  const depth = 10000;
  let text = 'HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n';
  for (let d = 1; d < depth; d++) text += `JOINT J${d}\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n`;
  text += '}\n'.repeat(depth) + 'MOTION\nFrames: 1\nFrame Time: 0.01\n' + '0 '.repeat(3 * depth) + '\n';
  refused(text, new RegExp(`nested deeper than ${LIMITS.maxDepth} joints`), 2 + 4 * LIMITS.maxDepth);
});

test('more frames x channels than the limit is refused before allocating', () => {
  const six = 'CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation';
  let text = `HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\n${six}\n`;
  for (let k = 0; k < 40; k++) text += `JOINT J${k}\n{\nOFFSET 0 1 0\n${six}\n}\n`;
  refused(
    `${text}}\nMOTION\nFrames: 400000\nFrame Time: 0.01\n0\n`,
    new RegExp(`400000 frames of 246 channels is more than the limit of ${LIMITS.maxValues} values`),
    208,
  );
});

test('more joints than the limit is a clear error', () => {
  let text = 'HIERARCHY\nROOT R\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n';
  for (let k = 0; k < LIMITS.maxJoints; k++) text += `JOINT J${k}\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\n}\n`;
  refused(text + '}\nMOTION\n', new RegExp(`more than ${LIMITS.maxJoints} joints`));
});

test('strictDecimal gives exactly what Number gives for every decimal it accepts', () => {
  let seed = 11;
  const rnd = (n) => (seed = (seed * 48271) % 2147483647) % n;
  const bytes = (s) => new TextEncoder().encode(s);
  for (let k = 0; k < 20000; k++) {
    const digits = (n) => Array.from({ length: n }, () => rnd(10)).join('');
    const exponent = rnd(4) ? '' : `e${rnd(2) ? '-' : ''}${rnd(320)}`;
    const s = `${['', '-', '+'][rnd(3)]}${digits(rnd(12))}.${digits(1 + rnd(19))}${exponent}`;
    assert.equal(strictDecimal(bytes(s), 0, s.length), Number(s), s);
  }
  for (const s of ['.0083333', '-0', '0.0', '123456789012345678901234', '1e-400', '4.9e-324']) {
    assert.equal(strictDecimal(bytes(s), 0, s.length), Number(s), s);
  }
});

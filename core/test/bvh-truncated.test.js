// A cut-off BVH (a download or copy stopped early): the reader says how many frames are whole
// (TruncatedMotionError.intactFrames) wherever the cut falls, and parseBVH(..., { intactFrames })
// opens exactly those, with the same values as the whole file's.
// Run: node --test core/test/bvh-truncated.test.js
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { parseBVH } from '../formats/bvh.js';
import { TruncatedMotionError, FormatError } from '../formats/errors.js';
import { makeDemoScene } from '../demo/make-demo-scene.js';
import { writeBVH } from '../formats/bvh.js';

const text = writeBVH(makeDemoScene({ seconds: 2, fps: 30 }).characters[0]);
const whole = parseBVH(text, { file: 'lead.bvh', keepRestFrame: true });
const motionStart = text.indexOf('\n', text.indexOf('Frame Time:')) + 1;

function cutAt(n) {
  try {
    parseBVH(text.slice(0, n), { file: 'lead.bvh', keepRestFrame: true });
  } catch (e) {
    return e;
  }
  return null;
}

test('wherever the motion is cut, the error says how many frames are whole', () => {
  const lines = text.slice(motionStart).split('\n');
  for (const k of [1, 7, 30, lines.length - 3]) {
    const atLine = motionStart + lines.slice(0, k).reduce((n, l) => n + l.length + 1, 0);
    for (const [where, n] of [
      ['at a line end', atLine],
      ['mid line', atLine + 20],
      ['mid value', atLine + 3],
    ]) {
      const e = cutAt(n);
      assert.ok(e instanceof TruncatedMotionError, `${where} after ${k} lines: ${e?.message}`);
      assert.ok(e instanceof FormatError, 'still a FormatError (servers answer 400)');
      assert.equal(e.name, 'FormatError', "and named so (the server's reader processes pass it on by name)");
      assert.equal(e.intactFrames, k, `${where} after ${k} lines`);
      assert.equal(e.frames, whole.frameCount);
      assert.match(e.message, /^lead\.bvh:\d+: /);
    }
  }
});

test('intactFrames opens the whole frames, the same values as the uncut file', () => {
  const e = cutAt(Math.floor(text.length * 0.7));
  const part = parseBVH(text.slice(0, Math.floor(text.length * 0.7)), {
    file: 'lead.bvh',
    keepRestFrame: true,
    intactFrames: e.intactFrames,
  });
  assert.equal(part.frameCount, e.intactFrames);
  assert.deepEqual(Array.from(part.motion), Array.from(whole.motion.subarray(0, e.intactFrames * whole.channelCount)));
});

test('a file that is not cut is not a TruncatedMotionError: a bad value in the middle, a missing HIERARCHY', () => {
  const bad = text.slice(0, motionStart + 5) + 'x' + text.slice(motionStart + 6);
  assert.ok(!(cutAt.call(null, text.length) instanceof Error));
  assert.throws(
    () => parseBVH(bad, { file: 'lead.bvh' }),
    (e) => !(e instanceof TruncatedMotionError),
  );
  assert.throws(
    () => parseBVH('notes', { file: 'notes.bvh' }),
    (e) => !(e instanceof TruncatedMotionError),
  );
});

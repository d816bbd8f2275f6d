// Characters at different frame rates meet on one timeline: makeScene resamples them and says so.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { parseBVH } from '../formats/bvh.js';
import { makeScene } from '../scene/scene.js';
import { forwardKinematics, jointLocalTransform } from '../scene/fk.js';
import { cmuTakes } from '../../tests/data-dir.js';

const [fileA, fileB] = cmuTakes()[0];
const read = (f) => parseBVH(fs.readFileSync(f), { file: path.basename(f) });

/** Every other frame of a 120 fps character: the same take at 60 fps. */
function halfRate(ch) {
  const C = ch.channelCount,
    F = Math.ceil(ch.frameCount / 2);
  const motion = new Float64Array(F * C);
  for (let f = 0; f < F; f++) motion.set(ch.motion.subarray(2 * f * C, (2 * f + 1) * C), f * C);
  return { ...ch, name: `${ch.name}-60`, frameTime: 2 / 120, frameCount: F, motion };
}

test('a 60 fps clip beside a 120 fps one is resampled to 120 fps and plays at its own speed', () => {
  const a = read(fileA),
    b = read(fileB);
  const slow = halfRate(b);
  const scene = makeScene([a, slow]);
  assert.equal(scene.fps, 120);
  assert.deepEqual(scene.resampled, [{ index: 1, name: slow.name, fromFps: 60, toFps: 120 }]);
  assert.deepEqual(makeScene([a, b]).resampled, [], 'equal rates: nothing resampled');
  const r = scene.characters[1];
  assert.equal(r.frameCount, 2 * (slow.frameCount - 1) + 1);
  assert.ok(Math.abs(r.frameTime - 1 / 120) < 1e-12);
  assert.equal(r.resampledFrom, 60);
  // at every 120 fps frame the resampled character is where the original 120 fps take is:
  // exactly on the kept frames; between them no further off than the midpoint of the
  // neighbouring frames' world positions is (the take's own jitter sets that bound)
  const J3 = 3 * b.joints.length;
  const p = new Float64Array(J3),
    q = new Float64Array(J3),
    p0 = new Float64Array(J3),
    p1 = new Float64Array(J3);
  let onKept = 0,
    between = 0,
    midpoint = 0;
  const mm = 1000 * b.unitMeters;
  const errs = [];
  for (let f = 0; f < r.frameCount; f++) {
    forwardKinematics(b, f, p);
    forwardKinematics(r, f, q);
    let d = 0;
    for (let k = 0; k < J3; k++) d = Math.max(d, Math.abs(p[k] - q[k]));
    if (f % 2 === 0) {
      onKept = Math.max(onKept, d);
      continue;
    }
    forwardKinematics(b, f - 1, p0);
    forwardKinematics(b, f + 1, p1);
    for (let k = 0; k < J3; k++) midpoint = Math.max(midpoint, Math.abs((p0[k] + p1[k]) / 2 - p[k]));
    between = Math.max(between, d);
    errs.push(d * mm);
  }
  assert.ok(onKept * mm < 1e-6, `kept frames differ by ${onKept * mm} mm`);
  assert.ok(between <= midpoint * 1.05, `frames between differ by ${between * mm} mm (midpoints ${midpoint * mm} mm)`);
  errs.sort((x, y) => x - y);
  assert.ok(errs[errs.length >> 1] < 3, `median ${errs[errs.length >> 1]} mm`);
  assert.equal(scene.frameCount, Math.min(a.frameCount, r.frameCount));
});

test('rotations are slerped in every channel order: the midpoint is halfway in angle', () => {
  for (const order of ['XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX']) {
    const channels = `Xposition Yposition Zposition ${[...order].map((a) => `${a}rotation`).join(' ')}`;
    const text =
      `HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 6 ${channels}\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n` +
      'MOTION\nFrames: 2\nFrame Time: 0.1\n0 0 0 10 80 -30\n2 4 6 170 -20 60\n';
    const ch = parseBVH(text, { unitMeters: 1 });
    const fast = { ...ch, frameTime: 0.05, frameCount: 1, motion: new Float64Array(6) };
    const scene = makeScene([fast, ch]);
    const r = scene.characters[1];
    assert.equal(r.frameCount, 3);
    const R = (c, f) => jointLocalTransform(c.joints[0], c.motion.subarray(f * 6, f * 6 + 6)).R;
    const angle = (m, n) => {
      // angle of m^T n
      let tr = 0;
      for (let i = 0; i < 3; i++) for (let k = 0; k < 3; k++) tr += m[3 * k + i] * n[3 * k + i];
      return Math.acos(Math.max(-1, Math.min(1, (tr - 1) / 2)));
    };
    const a0 = R(ch, 0),
      a1 = R(ch, 1),
      m = R(r, 1);
    // (acos near 1 resolves angles to about 1e-8 rad)
    assert.ok(Math.abs(angle(a0, m) - angle(m, a1)) < 1e-7, `${order}: ${angle(a0, m)} vs ${angle(m, a1)}`);
    assert.ok(Math.abs(angle(a0, m) - angle(a0, a1) / 2) < 1e-7, order);
    assert.ok(angle(R(r, 2), a1) < 1e-6, `${order}: the last frame is kept`);
    assert.deepEqual(Array.from(r.motion.subarray(6, 9)), [1, 2, 3], 'positions are linear');
  }
});

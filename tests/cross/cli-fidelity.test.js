// Fidelity of the duet CLI (issue #13), judged on the written BVH files read back by three.js's
// BVHLoader (tests/three-bvh.js), not by the project's own reader: every scale 1 returns the
// input, the export keeps the capture's frame rate and frame count, and a sharp flick between
// the solver's frames survives a retarget.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { parseBVH } from '../../core/formats/bvh.js';
import { cmuTakes, repoRoot } from '../data-dir.js';
import { bvhDeviation, threeBvhPositions } from '../three-bvh.js';

const [A, B] = cmuTakes()[0];
const cli = (args) => spawnSync(process.execPath, [path.join(repoRoot, 'bin/duet.js'), ...args], { encoding: 'utf8' });
const frameTimeLine = (text) => Number(/Frame Time:\s*(\S+)/.exec(text)[1]);

function retarget(files, args) {
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-fidelity-'));
  const report = path.join(out, 'report.json');
  const r = cli(['retarget', ...files, '--out', out, '--report', report, '--engine', 'native', '--quiet', ...args]);
  assert.equal(r.status, 0, r.stderr);
  return { out, report: JSON.parse(fs.readFileSync(report, 'utf8')) };
}

test('every scale 1: the written BVH is the input within 1 mm on every joint of every frame', () => {
  for (const method of ['mr', 'sp']) {
    const { out, report } = retarget([A, B], ['--scale', '1,1', '--method', method]);
    assert.equal(report.fidelity.identity, true);
    assert.ok(report.fidelity.identityMaxMm < 1, `engine: ${report.fidelity.identityMaxMm} mm`);
    report.characters.forEach((c, i) => {
      const input = fs.readFileSync([A, B][i], 'utf8');
      const written = fs.readFileSync(path.join(out, `${c.name}.bvh`), 'utf8');
      assert.equal(frameTimeLine(written), frameTimeLine(input), 'frame time');
      const d = bvhDeviation(input, written, parseBVH(input).unitMeters);
      assert.ok(d.maxM < 0.001, `${method} ${c.name}: ${(1000 * d.maxM).toFixed(3)} mm at ${JSON.stringify(d.worst)}`);
    });
  }
});

test("the export has the input's frame rate and frame count by default; --export-fps chooses another", () => {
  const input = parseBVH(fs.readFileSync(A, 'utf8'));
  const { out, report } = retarget([A, B], ['--scale', '1.1,0.9']);
  assert.equal(report.frames, Math.floor((input.frameCount - 1) / 4) + 1, 'the solver ran at 30 fps');
  const back = parseBVH(fs.readFileSync(path.join(out, `${report.characters[0].name}.bvh`), 'utf8'));
  assert.equal(back.frameCount, input.frameCount);
  assert.equal(back.frameTime, input.frameTime);
  const low = retarget([A, B], ['--scale', '1.1,0.9', '--export-fps', '30']);
  const back30 = parseBVH(fs.readFileSync(path.join(low.out, `${report.characters[0].name}.bvh`), 'utf8'));
  assert.equal(back30.frameCount, report.frames);
  assert.ok(Math.abs(back30.frameTime - 1 / 30) < 1e-9);
  assert.equal(low.report.export.fps, 30);
});

test("a sharp 120 fps flick between the solver's frames survives retargeting", () => {
  // RightForeArm turned 50 degrees for two capture frames (scene frames 101-102; the solver at
  // 30 fps sees frames 100 and 104 only)
  const text = fs.readFileSync(A, 'utf8');
  const ch = parseBVH(text);
  const joint = ch.joints.find((j) => j.name === 'RightForeArm');
  const column = joint.channelOffset + joint.channels.findIndex((c) => c.endsWith('rotation'));
  const lines = text.split(/\r?\n/);
  const first = lines.findIndex((l) => l.startsWith('Frame Time')) + 1; // the T-pose line, then scene frame 0
  for (const f of [101, 102]) {
    const values = lines[first + 1 + f].trim().split(/\s+/);
    values[column] = String(Number(values[column]) + 50);
    lines[first + 1 + f] = values.join(' ');
  }
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-flick-'));
  const flicked = path.join(dir, path.basename(A));
  fs.writeFileSync(flicked, lines.join('\n'));
  const { out, report } = retarget([flicked, B], ['--scale', '1.1,0.9']);
  // the hand's distance from the line between its positions at frames 100 and 104
  const flick = (bvhText) => {
    const p = threeBvhPositions(bvhText);
    const h = p.names.indexOf('RightHand');
    const at = (f) => [0, 1, 2].map((k) => p.positions[((1 + f) * p.bones + h) * 3 + k]);
    const a = at(100),
      b = at(104),
      x = at(101);
    return ch.unitMeters * Math.hypot(...x.map((v, k) => v - (0.75 * a[k] + 0.25 * b[k])));
  };
  const before = flick(fs.readFileSync(flicked, 'utf8'));
  const after = flick(fs.readFileSync(path.join(out, `${report.characters[0].name}.bvh`), 'utf8'));
  assert.ok(before > 0.05, `the flick moves the hand ${before} m`);
  assert.ok(after > 0.8 * before && after < 1.4 * before, `flick ${before.toFixed(3)} m in, ${after.toFixed(3)} m out`);
});

test("--clean-foot-skate holds planted feet still; by default they keep the input's own small slide", () => {
  const plain = retarget([A, B], ['--scale', '1,1', '--end', '240']).report;
  const clean = retarget([A, B], ['--scale', '1,1', '--end', '240', '--clean-foot-skate']).report;
  assert.equal(clean.cleanFootSkate, true);
  assert.ok(plain.fidelity.inputFootSlideMaxMm > 2, `the input's own skate: ${plain.fidelity.inputFootSlideMaxMm} mm`);
  const unchanged = Math.abs(plain.metrics.footSlideMaxMm - plain.fidelity.inputFootSlideMaxMm);
  assert.ok(unchanged < 0.5, "default: the input's slide, unchanged");
  assert.ok(clean.metrics.footSlideMaxMm < 1, `cleaned: ${clean.metrics.footSlideMaxMm} mm`);
  assert.ok(clean.fidelity.identityMaxMm > 1, 'cleaning changes the motion (it is not the identity)');
});

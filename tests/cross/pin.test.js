// A pinned contact (wasm/src/solver/terms/pin_contact_term.h) on the demo's take (CMU 22/23 #17) at the
// demo's scales 1.2 / 0.85: the Lead's left hand pinned to the Follow's right shoulder (RightArm, the
// shoulder joint) over two seconds. The native engine solves the same scene with and without the pin; the
// pinned distance (the captured one x the pair's mean scale, core/solver/pins.js) is held far closer with
// it. Both figures and both solve times are printed. Then `duet retarget --pin` end to end: --help lists
// it, the report holds the pin's error, and a bad --pin says what is wrong.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { cmuDir, repoRoot } from '../data-dir.js';
import { loadScene, runNativeEngine } from '../../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../../core/solver/solver-input.js';
import { pinDistanceError } from '../../core/solver/pins.js';
import { DEMO_PAIR, DEMO_SCALES } from '../../core/demo/demo-defaults.js';

const files = DEMO_PAIR.files.map((f) => path.join(cmuDir, f));
const FROM = 60,
  TO = 120;
const cli = (args) => spawnSync(process.execPath, [path.join(repoRoot, 'bin/duet.js'), ...args], { encoding: 'utf8' });

test('a pin holds its distance on a scaled solve far closer than the solve without it', async (t) => {
  const scene = await loadScene(files);
  const input = buildSolverInput(scene, { fps: 30 });
  const vertex = (c, name) =>
    input.vertexInfo.jointToVertex[c][scene.characters[c].joints.findIndex((j) => j.name === name)];
  const pin = { a: vertex(0, 'LeftHand'), b: vertex(1, 'RightArm'), from: FROM, to: TO, fadeIn: 10, fadeOut: 10 };
  const base = { scale: DEMO_SCALES, threads: 2 };
  const bytes = encodeSolverInput(input);
  const without = await runNativeEngine(bytes, settingsText(base), { quiet: true });
  const withPin = await runNativeEngine(bytes, settingsText({ ...base, pins: [pin] }), { quiet: true });
  const e0 = pinDistanceError(input, without.positions, pin, base),
    e1 = pinDistanceError(input, withPin.positions, pin, base);
  t.diagnostic(
    `pinned distance error over frames ${FROM}-${TO}: without the pin mean ${e0.meanMm.toFixed(1)} mm ` +
      `(max ${e0.maxMm.toFixed(1)}), with it ${e1.meanMm.toFixed(1)} mm (max ${e1.maxMm.toFixed(1)}); solve ` +
      `${without.report.timing.totalMs.toFixed(0)} ms without, ${withPin.report.timing.totalMs.toFixed(0)} ms with`,
  );
  assert.equal(e1.frames, TO - FROM + 1);
  assert.ok(e0.meanMm > 10, `the scaled solve alone moves the pair off the distance (${e0.meanMm.toFixed(1)} mm)`);
  assert.ok(e1.meanMm < e0.meanMm / 4, `held closer: ${e1.meanMm.toFixed(1)} vs ${e0.meanMm.toFixed(1)} mm`);
  assert.ok(e1.maxMm < 15, `worst frame ${e1.maxMm.toFixed(1)} mm`);
  // outside the range and its fades the pin changes little: the bone error stays the solve's
  assert.ok(Math.abs(withPin.report.metrics.boneErrorPct - without.report.metrics.boneErrorPct) < 0.5);
});

test('duet retarget --pin: in --help, the report holds its error, bad items say why', () => {
  const help = cli(['retarget', '--help']);
  assert.equal(help.status, 0);
  assert.match(help.stdout, /--pin A:JOINT,B:JOINT,FROM-TO\[,FADE\]/);
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-pin-'));
  const report = path.join(out, 'report.json');
  const args = ['retarget', ...files, '--scale', DEMO_SCALES.join(','), '--out', out, '--report', report];
  const r = cli([...args, '--engine', 'native', '--pin', `0:LeftHand,1:RightArm,${FROM}-${TO}`]);
  assert.equal(r.status, 0, r.stderr);
  assert.match(r.stderr, new RegExp(`pin 1 \\(frames ${FROM}-${TO}\\): distance held within [\\d.]+ mm`));
  const rep = JSON.parse(fs.readFileSync(report, 'utf8'));
  assert.equal(rep.pins.length, 1);
  assert.deepEqual([rep.pins[0].from, rep.pins[0].to, rep.pins[0].frames], [FROM, TO, TO - FROM + 1]);
  assert.ok(rep.pins[0].maxMm < 15, `${rep.pins[0].maxMm} mm`);
  for (const [item, message] of [
    ['0:LeftHand,1:Nose,1-2', /has no joint 'Nose'/],
    ['0:LeftHand,5:RightArm,1-2', /no character '5'/],
    ['0:LeftHand,1:RightArm,9-2', /frames 9-2 are not within/],
    ['0:LeftHand,1:RightArm', /is not A:JOINT,B:JOINT,FROM-TO/],
  ]) {
    const bad = cli([...args, '--pin', item]);
    assert.equal(bad.status, 2, `${item}: a command-line error (bin/commands/errors.js)`);
    assert.match(bad.stderr, message, item);
  }
});

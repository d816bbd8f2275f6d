// One naive retarget per language (issue #12): core/solver/naive-retarget.js (the editor's "Naive"
// view, the CLI's --target measures for characters without a rig) against the engine's
// naiveRetarget (wasm/src/solver/targets.cpp, whose measures the report calls "naive", through
// `duet-native naive`), on a CMU take with per-character scales, segment scales and a rig's length
// scales on some bones: the same positions within float rounding. Needs `node scripts/build.mjs`.
// SPDX-License-Identifier: GPL-3.0-or-later
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import test from 'node:test';
import { cmuTakes } from '../data-dir.js';
import { NATIVE_ENGINE, loadScene } from '../../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../../core/solver/solver-input.js';
import { naiveRetarget } from '../../core/solver/naive-retarget.js';

const [A, B] = cmuTakes().find((t) => t[0].includes('22_17')) ?? cmuTakes()[0];

function nativeNaive(input, settings) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-naive-'));
  try {
    const [sceneFile, settingsFile, outFile] = ['scene.bin', 'settings.txt', 'naive.bin'].map((f) => path.join(dir, f));
    fs.writeFileSync(sceneFile, encodeSolverInput(input));
    fs.writeFileSync(settingsFile, settingsText(settings));
    const r = spawnSync(NATIVE_ENGINE, ['naive', sceneFile, settingsFile, outFile], { encoding: 'utf8' });
    assert.equal(r.status, 0, r.stderr);
    const bytes = fs.readFileSync(outFile);
    return new Float64Array(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength));
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
}

test('the JS naive retarget equals the engine naive one (scales, segment scales, length scales)', async (t) => {
  assert.ok(fs.existsSync(NATIVE_ENGINE), `${NATIVE_ENGINE} is built (node scripts/build.mjs)`);
  const input = buildSolverInput(await loadScene([A, B]), { fps: 30 });
  // a rig's length targets on every fourth bone of the first character (legs among them)
  input.bones = input.bones.map((b, i) => ({ ...b, lengthScale: b.character === 0 && i % 4 === 0 ? 1.3 : 1 }));
  const cases = [
    { scale: [1, 1] },
    { scale: [1.2, 0.85] },
    { scale: [0.9, 1.15], segmentScale: [{ spine: 1.1, head: 0.9, arms: 1.25, legs: 0.8 }, { arms: 0.9 }] },
  ];
  for (const settings of cases) {
    const js = naiveRetarget(input, settings);
    const cpp = nativeNaive(input, settings);
    assert.equal(js.length, cpp.length);
    let worst = 0,
      moved = 0;
    for (let k = 0; k < js.length; k++) {
      worst = Math.max(worst, Math.abs(js[k] - cpp[k]));
      moved = Math.max(moved, Math.abs(js[k] - input.positions[k]));
    }
    t.diagnostic(
      `${JSON.stringify(settings)}: JS vs C++ ${worst.toExponential(2)} m; moved from the input ${moved.toFixed(3)} m`,
    );
    assert.ok(worst < 1e-9, `JS and C++ naive differ by ${worst} m`);
    assert.ok(moved > 0.01, 'the case moves the characters (lengthScale on)');
  }
});

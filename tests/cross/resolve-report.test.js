// A scene's second solve on the same engine handle (the editor's scale change) reports what a
// fresh handle reports for the same settings: the measures' parts kept per scene (the reference's
// contacts and overlaps, Retargeter::referenceMeasures; the input's balance, InputBalance) and the
// cached constant systems give the same report and the same positions as computing them anew.
import test from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { cmuTakes } from '../data-dir.js';
import { loadScene } from '../../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../../core/solver/solver-input.js';
import { createWasmSolver } from '../../core/solver/wasm-engine.js';
import { disposeDuetModule, loadDuetModule } from '../../core/solver/wasm-module.js';

const pair = cmuTakes().find(([a]) => path.basename(a) === '22_12.bvh') ?? cmuTakes()[0];

/** The report less its wall times (the "timing" object and each iteration's "ms"). */
function withoutTimes(o) {
  if (Array.isArray(o)) return o.map(withoutTimes);
  if (!o || typeof o !== 'object') return o;
  return Object.fromEntries(
    Object.entries(o)
      .filter(([k]) => k !== 'timing' && k !== 'ms')
      .map(([k, v]) => [k, withoutTimes(v)]),
  );
}

test('a re-solve on the same handle reports and solves as a fresh handle does', async () => {
  const bytes = encodeSolverInput(buildSolverInput(await loadScene(pair), { fps: 30 }));
  const module = await loadDuetModule({ poolSize: 2 });
  try {
    const settings = (scale) => settingsText({ method: 'mr', scale, balance: true, threads: 2 });
    const again = createWasmSolver(module, bytes, { threads: 2 });
    const first = again.run(settings([1.1, 0.9]));
    const second = again.run(settings([1.05, 0.95]));
    again.dispose();
    const fresh = createWasmSolver(module, bytes, { threads: 2 });
    const alone = fresh.run(settings([1.05, 0.95]));
    fresh.dispose();
    for (const out of [first, second, alone]) assert.equal(out.status, 'done');
    assert.ok(alone.report.balance.input.frames > 0, 'the input has supported frames to measure');
    assert.ok(alone.report.metrics.contactPairs > 0, 'the reference has contacts to measure');
    assert.notDeepEqual(withoutTimes(first.report), withoutTimes(second.report), 'the scales differ');
    assert.deepEqual(withoutTimes(second.report), withoutTimes(alone.report));
    assert.deepEqual(second.positions, alone.positions);
  } finally {
    disposeDuetModule(module);
  }
});

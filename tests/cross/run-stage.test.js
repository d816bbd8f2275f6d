// The asynchronous run's protocol (wasm/src/api/duet_solver_api.h): its stage says done only once
// the run has made its report. The solve session joins the run as soon as it reads done
// (solve-session.js, wasm-engine.js finish). In WASM a thread that the measures start begins only
// when the module's main thread takes the request, and that thread cannot while it waits in the
// join. So a stage that said done before the measures could stop the solver worker for good. This
// was seen once on a 10-minute take, with an idle renderer and no error. Needs `node scripts/build.mjs`.
// SPDX-License-Identifier: GPL-3.0-or-later
import test from 'node:test';
import assert from 'node:assert/strict';
import { cmuTakes } from '../data-dir.js';
import { loadScene } from '../../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../../core/solver/solver-input.js';
import { disposeDuetModule, loadDuetModule } from '../../core/solver/wasm-module.js';
import { runStopped, stageName } from '../../core/solver/engine-codes.js';

const [A, B] = cmuTakes()[0];

test('an asynchronous run says done only once its report is made', async () => {
  const bytes = encodeSolverInput(buildSolverInput(await loadScene([A, B]), { fps: 30 }));
  const module = await loadDuetModule({ poolSize: 2 });
  try {
    const ptr = module._malloc(bytes.length);
    module.HEAPU8.set(bytes, ptr);
    const handle = module._duet_solver_create(ptr, bytes.length, 2);
    module._free(ptr);
    assert.ok(handle, module.UTF8ToString(module._duet_last_error()));
    const stage = () => Atomics.load(module.HEAP32, module._duet_solver_stage(handle) >> 2);
    let last = null;
    for (const scale of [
      [1.1, 0.9],
      [1.05, 0.95],
    ]) {
      const settings = settingsText({ method: 'mr', scale, threads: 2 });
      assert.equal(module.ccall('duet_solver_start', 'number', ['number', 'string'], [handle, settings]), 0);
      while (!runStopped(stage())) await new Promise((r) => setTimeout(r, 1));
      assert.equal(stageName(stage()), 'done');
      // read before the join: the report the stage vouches for is this run's, whole
      const early = module.UTF8ToString(module._duet_solver_report(handle));
      const report = JSON.parse(early || 'null');
      assert.ok(report?.metrics && report.fidelity, 'the report holds the measures');
      assert.notEqual(report.metrics.boneErrorPct, last?.metrics.boneErrorPct, "this run's, not the last one's");
      last = report;
      assert.equal(module._duet_solver_finish(handle), 0);
      assert.equal(module.UTF8ToString(module._duet_solver_report(handle)), early);
    }
    module._duet_solver_destroy(handle);
  } finally {
    disposeDuetModule(module);
  }
});

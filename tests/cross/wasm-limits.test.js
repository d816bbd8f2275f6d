// The WebAssembly engine's fixed memory (1 GiB): a 60 s two-character clip solves in it, a 10-minute
// one is admitted, a clip too large for it (an hour) is refused with a clear message before any work (never an abort).
import test from 'node:test';
import assert from 'node:assert/strict';
import { cmuTakes } from '../data-dir.js';
import { loadScene } from '../../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../../core/solver/solver-input.js';
import { createWasmSolver } from '../../core/solver/wasm-engine.js';
import { disposeDuetModule, loadDuetModule } from '../../core/solver/wasm-module.js';
import { pingPongInput } from '../../bench/long-input.js';

const [A, B] = cmuTakes()[0];

test('60 s at 30 fps solves; 10 minutes is admitted; an hour is refused with a clear message', async () => {
  const input = buildSolverInput(await loadScene([A, B]), { fps: 30 });
  const module = await loadDuetModule({ poolSize: 2 });
  try {
    const solver = createWasmSolver(module, encodeSolverInput(pingPongInput(input, 1800)));
    const out = solver.run(settingsText({ method: 'mr', scale: [1.1, 0.9], threads: 2 }));
    assert.equal(out.status, 'done');
    assert.equal(out.positions.length, 1800 * input.vertices * 3);
    solver.dispose();
    // 10 minutes: preprocessed (the length cap that refused it is gone; its solve is bench/long-takes.mjs')
    const long = createWasmSolver(module, encodeSolverInput(pingPongInput(input, 18000)));
    assert.equal(long.frames, 18000);
    long.dispose();
    const t0 = Date.now();
    assert.throws(
      () => createWasmSolver(module, encodeSolverInput(pingPongInput(input, 108000))),
      /too large for the solver's memory \(108000 frames x \d+ vertices\): use a shorter range/,
    );
    assert.ok(Date.now() - t0 < 5000, 'refused before preprocessing');
    // the module is still usable afterwards
    const again = createWasmSolver(module, encodeSolverInput(input));
    assert.equal(again.run(settingsText({ method: 'mr', scale: [1.1, 0.9], threads: 1 })).status, 'done');
    again.dispose();
  } finally {
    disposeDuetModule(module);
  }
});

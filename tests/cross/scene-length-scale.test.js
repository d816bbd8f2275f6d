// The scene buffer's per-bone lengthScale (DUETSCN2) from JavaScript to the WebAssembly engine:
// bones with lengthScale 1.2 solve to the lengths of the user's scale 1.2, and a bone without
// one is encoded as 1. (Measured: bone means within 0.01 % of each other; the capsule radii
// differ, 1.2 x radius against radius, so collisions may differ a little.)
import test from 'node:test';
import assert from 'node:assert/strict';
import { cmuTakes } from '../data-dir.js';
import { loadScene } from '../../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../../core/solver/solver-input.js';
import { createWasmSolver } from '../../core/solver/wasm-engine.js';
import { disposeDuetModule, loadDuetModule } from '../../core/solver/wasm-module.js';

const [A, B] = cmuTakes()[0];

function meanBoneLengths(input, positions) {
  return input.bones.map((b) => {
    let sum = 0;
    for (let f = 0; f < input.frames; f++) {
      const o = f * input.vertices * 3;
      sum += Math.hypot(...[0, 1, 2].map((c) => positions[o + b.a * 3 + c] - positions[o + b.b * 3 + c]));
    }
    return sum / input.frames;
  });
}

test('lengthScale crosses the codec: 1.2 per bone reaches the bone lengths of scale 1.2', async () => {
  const full = buildSolverInput(await loadScene([A, B]), { fps: 30 });
  const input = { ...full, frames: 30, positions: full.positions.slice(0, 30 * full.vertices * 3) };
  const bytes = encodeSolverInput(input);
  assert.equal(new TextDecoder().decode(bytes.slice(0, 8)), 'DUETSCN2');
  const module = await loadDuetModule({ poolSize: 1 });
  try {
    const solve = (scene, scale) => {
      const solver = createWasmSolver(module, encodeSolverInput(scene));
      const out = solver.run(settingsText({ method: 'mr', scale, threads: 1 }));
      solver.dispose();
      assert.equal(out.status, 'done');
      return out.positions;
    };
    const user = meanBoneLengths(input, solve(input, [1.2, 1.2]));
    const own = meanBoneLengths(
      input,
      solve({ ...input, bones: input.bones.map((b) => ({ ...b, lengthScale: 1.2 })) }, [1, 1]),
    );
    const rel = user.map((l, i) => Math.abs(own[i] - l) / l);
    assert.ok(Math.max(...rel) < 1e-3, `largest relative difference of a bone's mean length ${Math.max(...rel)}`);
    const ones = encodeSolverInput({ ...input, bones: input.bones.map((b) => ({ ...b, lengthScale: 1 })) });
    assert.deepEqual(ones, bytes, 'no lengthScale encodes as 1');
  } finally {
    disposeDuetModule(module);
  }
});

// coldAndWarmStages(module, scene, settings, threads): the per-stage times a fresh process pays,
// then the same again warm. Cold: the first preprocessing and solve of the scene in this
// process (what a user's first solve pays: the first tier of the JIT, code compiled on first
// call); warm: the scene preprocessed three more times (the fastest) and re-solved three times
// (the fastest: the factorisations reused). Pure over the module: run by bench/wasm-cold.mjs in
// a fresh Node process and by bench/wasm-cold-browser.js in a fresh Chromium's worker.
// Returns { preprocessMs, lv0Ms, lv1Ms, totalMs, warm: { the same } }.
//
// firstAfter(module, demo, scene, settings, threads): the scene's first preprocessing and solve
// in a process whose module has just preprocessed and solved the demo (another take): what a
// user's own first take pays in the editor, which opens on the demo and solves it.
import { createWasmSolver } from '../core/solver/wasm-engine.js';

const stages = ({ preprocessMs, lv0Ms, lv1Ms, totalMs }) => ({ preprocessMs, lv0Ms, lv1Ms, totalMs });

/** fn(solver) on a fresh solver of scene, disposed after it. */
function withSolver(module, scene, threads, fn) {
  const solver = createWasmSolver(module, scene, { threads });
  try {
    return fn(solver);
  } finally {
    solver.dispose();
  }
}

/** A solver's first preprocessing and solve of its scene. */
const firstSolve = (solver, settings) => ({ ...solver.run(settings).report.timing, preprocessMs: solver.preprocessMs });

export function coldAndWarmStages(module, scene, settings, threads = 1) {
  const onScene = (fn) => withSolver(module, scene, threads, fn);
  const solve = (solver) => solver.run(settings).report.timing;
  const cold = onScene((solver) => firstSolve(solver, settings));
  // the first preprocessing after the cold run still meets functions V8 has not yet optimised
  const preprocessMs = Math.min(...[1, 2].map(() => onScene((solver) => solver.preprocessMs)));
  const warm = onScene((solver) => {
    const runs = [1, 2, 3].map(() => solve(solver)).sort((a, b) => a.totalMs - b.totalMs);
    return { ...runs[0], preprocessMs: Math.min(preprocessMs, solver.preprocessMs) };
  });
  return { ...stages(cold), warm: stages(warm) };
}

export function firstAfter(module, demo, scene, settings, threads = 1) {
  withSolver(module, demo, threads, (solver) => firstSolve(solver, settings));
  return stages(withSolver(module, scene, threads, (solver) => firstSolve(solver, settings)));
}

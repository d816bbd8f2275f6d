// A long take's solver input from solver-input.worker.js (so opening it never freezes the page);
// on this thread where workers do not exist or the worker fails. No React here.
import { buildSolverInput } from '../../../core/solver/solver-input.js';

/** Solver frames past which the input is built in the worker (2 minutes at 30 fps). */
export const LONG_INPUT_FRAMES = 3600;

/** Does this scene's input go to the worker? Props and rig targets stay here (not plain data). */
export function buildsInWorker(scene, fps, targets) {
  if (!scene || typeof Worker === 'undefined' || scene.props?.length || targets?.some(Boolean)) return false;
  return (scene.frameCount / scene.fps) * fps > LONG_INPUT_FRAMES;
}

/** scene -> a promise of buildSolverInput(scene, { fps }), built in the worker. */
export function solverInputInWorker(scene, fps) {
  let worker;
  try {
    worker = new Worker(new URL('./solver-input.worker.js', import.meta.url), { type: 'module', name: 'duet-input' });
  } catch {
    return Promise.resolve(buildSolverInput(scene, { fps }));
  }
  return new Promise((resolve, reject) => {
    worker.onmessage = ({ data }) => (data.error ? reject(new Error(data.error)) : resolve(data.input));
    worker.onerror = (e) => reject(new Error(e.message || 'the solver input worker failed'));
    worker.postMessage({ scene: { ...scene, props: undefined }, fps });
  }).finally(() => worker.terminate());
}

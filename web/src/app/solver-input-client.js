// The page's handle on the take worker (solver-input.worker.js): the solver input of a scene
// without props or rig targets is built there (a long take never freezes the page), and the
// naive retarget and the break frames of an input built there are computed there too. Scenes with
// props or rig targets, and pages without workers, build on this thread as before. No React here.
//   const client = createSolverInputClient();
//   const input = await client.build(scene, fps);   // input.bytes: the encoded scene (solver-input.js)
//   client.holds(input)  -> is this input the worker's (naive and breaks can go there)?
//   await client.naive(input, scales); await client.breaks(input, { scales, plants, positions });
//   client.release(input)  -> the page no longer shows it: the worker lets it go
import { sceneVertices } from '../../../core/scene/vertices.js';

/** Does this scene's input go to the worker? Props and rig targets stay here (not plain data). */
export function buildsInWorker(scene, targets) {
  return !!scene && typeof Worker !== 'undefined' && !scene.props?.length && !targets?.some(Boolean);
}

export function createSolverInputClient() {
  const worker = new Worker(new URL('./solver-input.worker.js', import.meta.url), {
    type: 'module',
    name: 'duet-input',
  });
  const pending = new Map();
  let next = 1;
  const held = new WeakMap(); // input -> the worker's id for it
  worker.onmessage = ({ data }) => {
    const p = pending.get(data.id);
    if (!p) return;
    pending.delete(data.id);
    if (data.error) p.reject(new Error(data.error));
    else p.resolve(data);
  };
  worker.onerror = (e) => {
    const err = new Error(e?.message || 'the solver input worker failed');
    for (const p of pending.values()) p.reject(err);
    pending.clear();
  };
  const request = (type, fields) =>
    new Promise((resolve, reject) => {
      const id = next++;
      pending.set(id, { resolve, reject });
      worker.postMessage({ ...fields, type, id });
    });
  return {
    /** scene -> buildSolverInput(scene, { fps }) as on the page, with `bytes` (encodeSolverInput's). */
    async build(scene, fps) {
      const { id, input, bytes } = await request('build', { scene: { ...scene, props: undefined }, fps });
      // positionsAt does not cross: the same forward kinematics here, for what reads it (rig exports)
      input.vertexInfo.positionsAt = sceneVertices(scene).positionsAt;
      Object.defineProperty(input, 'bytes', { value: bytes, enumerable: false });
      held.set(input, id);
      return input;
    },
    holds: (input) => held.has(input),
    async naive(input, scales) {
      return (await request('naive', { input: held.get(input), scales })).positions;
    },
    async breaks(input, { scales, plants, positions }) {
      const { naive, result } = await request('breaks', { input: held.get(input), scales, plants, positions });
      return { naive, result };
    },
    release(input) {
      const id = held.get(input);
      if (id === undefined) return;
      held.delete(input);
      request('release', { input: id }).catch(() => {});
    },
    dispose() {
      worker.terminate();
    },
  };
}

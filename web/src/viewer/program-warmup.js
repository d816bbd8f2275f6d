// Shader programs linked before they are first drawn (issue 14: the UI never blocks). three links a
// material's program on its first draw, and that draw waits for the link (getProgramInfoLog): up to
// seconds under SwiftShader for a MeshStandardMaterial. Two things keep it off the page's path:
//  - prepare(): once the view's content has changed, when the page is idle, three's compileAsync over
//    the whole scene; its compile reaches hidden objects too, so a layer switched on later (ghost,
//    mesh, capsules, plants, balance) finds its program linked in the GPU process already;
//  - hold(root): an object about to be drawn with a program not linked yet stays off the camera's
//    layer until compileAsync resolves (with KHR_parallel_shader_compile the page polls the link and
//    never waits; without it, as under SwiftShader, three resolves at once and the first draw waits).
//    Programs already linked (the shared materials of shared-materials.js) draw it at once.
//   const warmup = createProgramWarmup({ renderer, scene, camera, onReady: requestRender });
export const HELD_LAYER = 31; // never enabled on the camera: neither the main nor the shadow pass draws it
const IDLE_TIMEOUT_MS = 1000; // prepare() runs by then even on a page that is never idle

const whenIdle = (fn) =>
  typeof requestIdleCallback === 'function'
    ? requestIdleCallback(fn, { timeout: IDLE_TIMEOUT_MS })
    : setTimeout(fn, IDLE_TIMEOUT_MS);

export function createProgramWarmup({ renderer, scene, camera, onReady }) {
  let scheduled = false,
    disposed = false,
    held = 0,
    linked = 0; // programs prepare() and hold() made before any draw asked for them
  const programCount = () => renderer.info.programs?.length ?? 0;
  // without the extension three cannot tell when a link is done: holding would only add its 10 ms
  const parallel = renderer.extensions.has('KHR_parallel_shader_compile');

  const named = (p) => `${p.id} ${p.name}`;

  /** compileAsync of `root` (lights and fog from the scene); -> { made: new programs, ready }. */
  function compile(root) {
    const before = programCount();
    const ready = renderer.compileAsync(root, camera, scene);
    const made = programCount() - before;
    linked += made;
    return { made, ready };
  }

  function prepare() {
    if (scheduled || disposed) return;
    scheduled = true;
    whenIdle(() => {
      scheduled = false;
      if (!disposed) compile(scene);
    });
  }

  function hold(root) {
    if (disposed || !root) return;
    const { made, ready } = compile(root);
    if (!made || !parallel) return;
    const objects = [];
    root.traverse((o) => {
      if (o.layers.isEnabled(0)) objects.push(o);
    });
    for (const o of objects) o.layers.set(HELD_LAYER);
    held += 1;
    ready.then(() => {
      held -= 1;
      for (const o of objects) o.layers.set(0);
      if (!disposed) onReady?.();
    });
  }

  return {
    prepare,
    hold,
    /** For tests: { scheduled (a prepare() to come), held (roots waiting for their programs), linked (by
     *  prepare and hold), programs (those in use as "id material", three's order) }. */
    info() {
      return { scheduled, held, linked, programs: (renderer.info.programs ?? []).map(named) };
    },
    dispose() {
      disposed = true;
    },
  };
}

// @ts-check
// The solver on the WebAssembly module (wasm/src/api/duet_solver_api.h): one handle per
// preprocessed scene. Used by the solver worker in the browser and by the CLI's wasm engine.
// Its API is typed in wasm-engine.d.ts; the codes it reads are named in engine-codes.js.
import { KEYFRAME_METHOD, RUN_STATUS } from './engine-codes.js';

/** @param {number} status @returns {'done' | 'cancelled'} */
const statusName = (status) => (status === RUN_STATUS.cancelled ? 'cancelled' : 'done');

/**
 * createWasmSolver(module, sceneBytes, { threads }) -> solver; throws with the engine's message.
 * threads: workers for the preprocessing (the per-frame mesh and Laplacian), default the
 * module's pthread pool. Checked against wasm-engine.d.ts (`npm run typecheck`).
 * @param {import('./wasm-module.js').DuetModule} module
 * @param {Uint8Array} sceneBytes
 * @param {{ threads?: number }} [options]
 * @returns {import('./wasm-engine.js').WasmSolver}
 */
export function createWasmSolver(module, sceneBytes, { threads = module.duetPoolSize ?? 1 } = {}) {
  const ptr = module._malloc(sceneBytes.length);
  if (!ptr)
    throw new Error(`the scene (${(sceneBytes.length / 1048576).toFixed(1)} MiB) does not fit in the solver's memory`);
  module.HEAPU8.set(sceneBytes, ptr);
  const handle = module._duet_solver_create(ptr, sceneBytes.length, threads);
  module._free(ptr);
  if (!handle) throw new Error(module.UTF8ToString(module._duet_last_error()));
  const frames = module._duet_solver_frames(handle);
  const vertices = module._duet_solver_vertices(handle);
  const cancelIndex = module._duet_solver_cancel_flag(handle) >> 2;
  let unlisten = () => {}; // removes the abort listener of the asynchronous run's token
  const n = frames * vertices * 3;
  /** @param {number} p */
  const readF64 = (p) => (p ? new Float64Array(module.HEAPF64.buffer, p, n).slice() : null);
  // Calls fn(handle, settingsPointer) with the settings as a C string; throws the engine's error.
  /** @param {string} settings @param {(handle: number, settings: number) => number} fn */
  const withSettings = (settings, fn) => {
    const bytes = new TextEncoder().encode(settings);
    const sp = module._malloc(bytes.length + 1);
    module.HEAPU8.set(bytes, sp);
    module.HEAPU8[sp + bytes.length] = 0;
    const status = fn(handle, sp);
    module._free(sp);
    if (status < 0) throw new Error(module.UTF8ToString(module._duet_last_error()));
    return status;
  };
  return {
    frames,
    vertices,
    preprocessMs: module._duet_solver_preprocess_ms(handle),
    /** Synchronous solve: { status: 'done' | 'cancelled', report, positions, preview }. */
    run(settings) {
      const status = withSettings(settings, module._duet_solver_run);
      return {
        status: statusName(status),
        report: JSON.parse(module.UTF8ToString(module._duet_solver_report(handle))),
        positions: readF64(module._duet_solver_positions(handle)),
        preview: readF64(module._duet_solver_preview(handle)),
      };
    },
    /** Reconstruction error (eq. 4) of count keyframes by 'fd' or 'cs'. */
    keyframeError(method, count) {
      return module._duet_solver_keyframe_error(handle, KEYFRAME_METHOD[method] ?? -1, count);
    },
    meshEdges(frame) {
      let cap = 1024;
      for (;;) {
        const out = module._malloc(cap * 8);
        const got = module._duet_solver_mesh_edges(handle, frame, out, cap);
        const edges = got > 0 ? new Uint32Array(module.HEAP32.buffer, out, 2 * got).slice() : new Uint32Array(0);
        module._free(out);
        if (got >= -1) return edges;
        cap = -got;
      }
    },
    /**
     * Asynchronous run (pthread): returns { windows: Int32Array of [k0, k1] pairs } at once; then
     * watch stage(), windowState(w), liveFrames(); call finish() once runStopped(stage()).
     * `signal` (an AbortSignal, the solve session's token) cancels the run when aborted.
     */
    start(settings, playhead = 0, signal = undefined) {
      withSettings(settings, module._duet_solver_start);
      this.setPlayhead(playhead);
      // the solve session's token: its abort stops the run and the pthreads solving its windows
      // within one iteration (the engine reads the flag between iterations)
      if (signal) {
        const stop = () => Atomics.store(module.HEAP32, cancelIndex, 1);
        if (signal.aborted) stop();
        else {
          signal.addEventListener('abort', stop, { once: true });
          unlisten = () => signal.removeEventListener('abort', stop);
        }
      }
      const count = module._duet_solver_window_count(handle);
      const wp = module._duet_solver_windows(handle);
      const kc = module._duet_solver_keyframe_count(handle);
      const kp = module._duet_solver_keyframes(handle);
      return {
        windows: count ? new Int32Array(module.HEAP32.buffer, wp, 2 * count).slice() : new Int32Array(0),
        keyframes: kc ? new Int32Array(module.HEAP32.buffer, kp, kc).slice() : new Int32Array(0),
      };
    },
    /** The run's STAGE code (engine-codes.js: idle, keyframes, lv0, lv1, done, cancelled, error). */
    stage() {
      return Atomics.load(module.HEAP32, module._duet_solver_stage(handle) >> 2);
    },
    setPlayhead(frame) {
      Atomics.store(module.HEAP32, module._duet_solver_playhead(handle) >> 2, frame | 0);
    },
    /** Window w's WINDOW_STATE code (pending, solving, solved). */
    windowState(w) {
      return Atomics.load(module.HEAP32, (module._duet_solver_window_states(handle) >> 2) + w);
    },
    /**
     * Frames [first, last] of the live buffer as a Float32Array copy (metres): one typed-array set,
     * no intermediate list of numbers (a whole take's is 3 million of them).
     */
    liveFrames(first, last) {
      const base = module._duet_solver_live(handle);
      const from = base + first * vertices * 3 * 8;
      const out = new Float32Array((last - first + 1) * vertices * 3);
      out.set(new Float64Array(module.HEAPF64.buffer, from, out.length));
      return out;
    },
    /** Once runStopped(stage()): joins the run; { status, report } (status 'done' | 'cancelled'). */
    finish() {
      unlisten(); // a later abort of this run's token must not stop the next run
      unlisten = () => {};
      const status = module._duet_solver_finish(handle);
      if (status < 0) throw new Error(module.UTF8ToString(module._duet_last_error()));
      return {
        status: statusName(status),
        report: JSON.parse(module.UTF8ToString(module._duet_solver_report(handle)) || 'null'),
      };
    },
    dispose() {
      module._duet_solver_destroy(handle);
    },
  };
}

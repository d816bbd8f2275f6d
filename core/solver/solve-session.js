// The solver worker's side of on-the-fly retargeting (the paper's section 5.3): one scene at a
// time, one run at a time. A new solve cancels the run in flight (it stops within one
// iteration) and starts when that one has ended. While a run goes on, the worker watches the
// module's shared memory and streams to the page, as soon as each is final: the Lv0 preview
// (keyframes solved, in-betweens interpolated), then every Lv1 window, then the report.
//
// Requests (page -> worker), replies by id:
//   { type: 'setScene', id, scene: Uint8Array }  -> { frames, vertices, preprocessMs }
//        (a run in flight is cancelled first and its job ends with 'cancelled')
//   { type: 'solve', id, job, settings: string, playhead } -> { job }   (job: the page's number)
//   { type: 'playhead', id, frame }                -> {}   (reorders the windows not yet taken)
//   { type: 'cancel', id }                         -> {}
//   { type: 'keyframeCurve', id, counts: number[] } -> { fd: number[], cs: number[] } (eq. 4, m^2)
//   { type: 'sceneMeshEdges', id, frame }          -> { edges: Uint32Array } (the preprocessed mesh)
// Events (worker -> page), no id:
//   { type: 'solveEvent', job, event: 'started', windows: Int32Array [k0, k1, ...], keyframes: Int32Array }
//   { type: 'solveEvent', job, event: 'lv0', positions: Float32Array (frames*vertices*3), ms }
//   { type: 'solveEvent', job, event: 'solving', index, ms }   (a thread took the window)
//   { type: 'solveEvent', job, event: 'window', index, first, last, positions: Float32Array, ms }
//   { type: 'solveEvent', job, event: 'done' | 'cancelled', report, ms }
//   { type: 'solveEvent', job, event: 'error', message }
import { createWasmSolver } from './wasm-engine.js';
import { WINDOW_STATE, previewReady, runStopped } from './engine-codes.js';

const POLL_MS = 2;

export function createSolveSession(post) {
  let solver = null;
  let run = null;       // { job, windows, sent: Uint8Array, lv0Sent, t0 }
  let queued = null;    // { job, settings, playhead }

  function startQueued() {
    if (!queued || run) return;
    const { job, settings, playhead } = queued;
    queued = null;
    try {
      const { windows, keyframes } = solver.start(settings, playhead);
      run = { job, windows, sent: new Uint8Array(windows.length / 2), taken: new Uint8Array(windows.length / 2), lv0Sent: false, t0: performance.now() };
      post({ type: 'solveEvent', job, event: 'started', windows, keyframes }, []);
      setTimeout(poll, POLL_MS);
    } catch (e) {
      post({ type: 'solveEvent', job, event: 'error', message: e.message }, []);
      startQueued();
    }
  }

  function poll() {
    if (!run) return;
    const stage = solver.stage();
    const ms = performance.now() - run.t0;
    if (previewReady(stage) && !run.lv0Sent) {
      run.lv0Sent = true;
      const positions = solver.liveFrames(0, solver.frames - 1);
      post({ type: 'solveEvent', job: run.job, event: 'lv0', positions, ms }, [positions.buffer]);
    }
    if (run.lv0Sent) {
      for (let w = 0; w < run.sent.length; w++) {
        const state = run.sent[w] ? WINDOW_STATE.solved : solver.windowState(w);
        if (state === WINDOW_STATE.solving && !run.taken[w]) {
          run.taken[w] = 1;
          post({ type: 'solveEvent', job: run.job, event: 'solving', index: w, ms }, []);
        }
        if (run.sent[w] || state !== WINDOW_STATE.solved) continue;
        run.sent[w] = 1;
        const first = run.windows[2 * w] + 1, last = run.windows[2 * w + 1] - 1;
        const positions = solver.liveFrames(first, last);
        post({ type: 'solveEvent', job: run.job, event: 'window', index: w, first, last, positions, ms }, [positions.buffer]);
      }
    }
    if (runStopped(stage)) {
      const job = run.job;
      run = null;
      try {
        const { status, report } = solver.finish();
        post({ type: 'solveEvent', job, event: status, report, ms }, []);
      } catch (e) {
        post({ type: 'solveEvent', job, event: 'error', message: e.message }, []);
      }
      startQueued();
      return;
    }
    setTimeout(poll, POLL_MS);
  }

  return {
    async setScene(module, msg) {
      // a new scene ends the work on the old one: drop what is queued, stop what runs
      if (queued) { post({ type: 'solveEvent', job: queued.job, event: 'cancelled', report: null, ms: 0 }, []); queued = null; }
      if (run) {
        solver.cancel();
        while (run) await new Promise((r) => setTimeout(r, POLL_MS));
      }
      if (solver) solver.dispose();
      solver = null;
      solver = createWasmSolver(module, msg.scene);
      return { reply: { frames: solver.frames, vertices: solver.vertices, preprocessMs: solver.preprocessMs } };
    },
    solve(module, msg) {
      if (!solver) throw new Error('no scene: send setScene first');
      const job = msg.job;
      if (queued) post({ type: 'solveEvent', job: queued.job, event: 'cancelled', report: null, ms: 0 }, []);
      queued = { job, settings: msg.settings, playhead: msg.playhead ?? 0 };
      if (run) solver.cancel();
      else startQueued();
      return { reply: { job } };
    },
    playhead(module, msg) {
      if (solver) solver.setPlayhead(msg.frame);
      return { reply: {} };
    },
    keyframeCurve(module, msg) {
      if (!solver) throw new Error('no scene: send setScene first');
      const fd = msg.counts.map((n) => solver.keyframeError('fd', n));
      const cs = msg.counts.map((n) => solver.keyframeError('cs', n));
      return { reply: { counts: msg.counts, fd, cs } };
    },
    sceneMeshEdges(module, msg) {
      if (!solver) throw new Error('no scene: send setScene first');
      const edges = solver.meshEdges(msg.frame);
      return { reply: { edges }, transfer: [edges.buffer] };
    },
    cancel() {
      if (queued) { post({ type: 'solveEvent', job: queued.job, event: 'cancelled', report: null, ms: 0 }, []); queued = null; }
      if (run) solver.cancel();
      return { reply: {} };
    },
  };
}

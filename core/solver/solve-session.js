// The solver worker's side of on-the-fly retargeting (the paper's section 5.3): one scene at a
// time, one run at a time. Each solve has a token (an AbortSignal, the page's solve session on
// this side of the worker boundary): aborting it drops the solve while it waits, or stops its run
// and the module's pthreads within one iteration (wasm-engine.js start). A new solve, a new scene
// and 'cancel' abort the token in flight; the next run starts when that one has ended. While a
// run goes on, the worker watches the module's shared memory and streams to the page, as soon as
// each is final: the Lv0 preview (keyframes solved, in-betweens interpolated) of each run of
// windows whose Lv0 chunks are solved (a long take's Lv0 comes in chunks, from the playhead
// outward: solver/multiresolution.h), every Lv1 window, 'lv0' when the whole preview is done,
// then the report.
//
// Requests (page -> worker), replies by id:
//   { type: 'setScene', id, scene: Uint8Array }  -> { frames, vertices, preprocessMs }
//        (a run in flight is cancelled first and its job ends with 'cancelled')
//   { type: 'solve', id, job, settings: string, playhead } -> { job }   (job: the page's number)
//   { type: 'playhead', id, frame }                -> {}   (reorders the windows not yet taken)
//   { type: 'cancel', id, job? }                   -> {}   (aborts that job's token, or the one in flight)
//   { type: 'keyframeCurve', id, counts: number[] } -> { fd: number[], cs: number[] } (eq. 4, m^2)
//   { type: 'sceneMeshEdges', id, frame }          -> { edges: Uint32Array } (the preprocessed mesh)
// Events (worker -> page), no id:
//   { type: 'solveEvent', job, event: 'started', windows: Int32Array [k0, k1, ...], keyframes: Int32Array,
//     startMs }   (startMs: the engine's start on this thread: settings parse, targets, keyframes)
//   { type: 'solveEvent', job, event: 'preview', first, last, positions: Float32Array, draft, ms }
//        (frames first..last of the Lv0 preview, keyframes included; before any window in them;
//        draft: their chunk's keyframes before its bone stages, the final preview follows)
//   { type: 'solveEvent', job, event: 'lv0', positions?: Float32Array (frames*vertices*3), ms }
//        (every chunk done; positions only when no preview came before: a take without windows)
//   { type: 'solveEvent', job, event: 'solving', index, ms }   (a thread took the window)
//   { type: 'solveEvent', job, event: 'window', index, first, last, positions: Float32Array, ms }
//   { type: 'solveEvent', job, event: 'done' | 'cancelled', report, positions?, ms } (positions: the
//   whole take, when the polish or the separation pass revised frames after their windows)
//   { type: 'solveEvent', job, event: 'error', message }
import { createWasmSolver } from './wasm-engine.js';
import { WINDOW_STATE, previewLevel, previewReady, runStopped } from './engine-codes.js';

const POLL_MS = 2;

export function createSolveSession(post) {
  let solver = null;
  let run = null; // { job, windows, sent: Uint8Array, lv0Sent, t0 }
  let queued = null; // { job, settings, playhead, signal }
  const tokens = new Map(); // job -> AbortController, from the solve request to the end of its run

  const cancelled = (job) => post({ type: 'solveEvent', job, event: 'cancelled', report: null, ms: 0 }, []);
  /** Aborts every token in flight (the run's and the queued one's); an aborted queued solve ends here. */
  function abortAll() {
    for (const token of tokens.values()) token.abort();
  }
  function enqueue(job, settings, playhead) {
    const token = new AbortController();
    tokens.set(job, token);
    queued = { job, settings, playhead, signal: token.signal };
    token.signal.addEventListener('abort', () => {
      if (queued?.job !== job) return; // running: the engine stops it, poll() reports it
      queued = null;
      tokens.delete(job);
      cancelled(job);
    });
  }

  // One 'preview' event per run of adjacent windows whose preview came further since the last poll:
  // a draft (their Lv0 chunk before its bone stages, draft: true), then the final one.
  function sendPreviews(states, ms) {
    const W = states.length;
    for (let w = 0; w < W; w++) {
      const level = previewLevel(states[w]);
      if (level <= run.previewed[w]) continue;
      let end = w;
      run.previewed[w] = level;
      while (
        end + 1 < W &&
        run.previewed[end + 1] < level &&
        previewLevel(states[end + 1]) === level &&
        run.windows[2 * (end + 1)] === run.windows[2 * end + 1]
      )
        run.previewed[++end] = level;
      const first = run.windows[2 * w],
        last = run.windows[2 * end + 1];
      const positions = solver.liveFrames(first, last);
      const draft = level === 1;
      post({ type: 'solveEvent', job: run.job, event: 'preview', first, last, positions, draft, ms }, [
        positions.buffer,
      ]);
      w = end;
    }
  }

  function startQueued() {
    if (!queued || run) return;
    const { job, settings, playhead, signal } = queued;
    queued = null;
    try {
      const t0 = performance.now();
      const { windows, keyframes } = solver.start(settings, playhead, signal);
      const startMs = performance.now() - t0;
      const W = windows.length / 2;
      run = {
        job,
        windows,
        sent: new Uint8Array(W),
        taken: new Uint8Array(W),
        previewed: new Uint8Array(W),
        lv0Sent: false,
        t0: performance.now(),
      };
      post({ type: 'solveEvent', job, event: 'started', windows, keyframes, startMs }, []);
      setTimeout(poll, POLL_MS);
    } catch (e) {
      tokens.delete(job);
      post({ type: 'solveEvent', job, event: 'error', message: e.message }, []);
      startQueued();
    }
  }

  // A poll that throws (a call into the module, or an event the page cannot take) must not leave
  // the page waiting for a 'done' that never comes: the run is stopped, joined once it has stopped,
  // and its job ends with 'error'; the session then takes the next solve.
  function poll() {
    if (!run) return;
    if (!run.failure) {
      try {
        pollRun();
        return;
      } catch (e) {
        if (!run) {
          startQueued(); // it threw after the run had ended
          return;
        }
        run.failure = e;
        tokens.get(run.job)?.abort(); // the engine stops within one iteration
      }
    }
    if (!runStopped(solver.stage())) {
      setTimeout(poll, POLL_MS);
      return;
    }
    const { job, failure } = run;
    run = null;
    tokens.delete(job);
    try {
      solver.finish();
    } catch {
      // the poll's failure is the one to tell
    }
    try {
      post({ type: 'solveEvent', job, event: 'error', message: failure.message }, []);
    } finally {
      startQueued();
    }
  }

  function pollRun() {
    const stage = solver.stage();
    const ms = performance.now() - run.t0;
    const W = run.sent.length;
    const states = new Int32Array(W);
    for (let w = 0; w < W; w++) states[w] = run.sent[w] ? WINDOW_STATE.solved : solver.windowState(w);
    sendPreviews(states, ms);
    if (previewReady(stage) && !run.lv0Sent) {
      run.lv0Sent = true;
      if (W === 0) {
        const positions = solver.liveFrames(0, solver.frames - 1);
        post({ type: 'solveEvent', job: run.job, event: 'lv0', positions, ms }, [positions.buffer]);
      } else {
        post({ type: 'solveEvent', job: run.job, event: 'lv0', ms }, []);
      }
    }
    for (let w = 0; w < W; w++) {
      const state = states[w];
      if (state === WINDOW_STATE.solving && !run.taken[w]) {
        run.taken[w] = 1;
        post({ type: 'solveEvent', job: run.job, event: 'solving', index: w, ms }, []);
      }
      if (run.sent[w] || state !== WINDOW_STATE.solved) continue;
      run.sent[w] = 1;
      const first = run.windows[2 * w] + 1,
        last = run.windows[2 * w + 1] - 1;
      const positions = solver.liveFrames(first, last);
      post({ type: 'solveEvent', job: run.job, event: 'window', index: w, first, last, positions, ms }, [
        positions.buffer,
      ]);
    }
    if (runStopped(stage)) {
      const job = run.job;
      run = null;
      tokens.delete(job);
      try {
        const { status, report } = solver.finish();
        // the polish and the separation pass revise frames after their windows were sent: the
        // whole take then goes with 'done' (the viewer, the share and the exports read live.positions)
        const revised = (report?.polish?.windowsPolished ?? 0) > 0 || (report?.separation?.runs ?? 0) > 0;
        const positions = status === 'done' && revised ? solver.liveFrames(0, solver.frames - 1) : null;
        post({ type: 'solveEvent', job, event: status, report, positions, ms }, positions ? [positions.buffer] : []);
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
      abortAll();
      while (run) await new Promise((r) => setTimeout(r, POLL_MS));
      if (solver) solver.dispose();
      solver = null;
      solver = createWasmSolver(module, msg.scene);
      return { reply: { frames: solver.frames, vertices: solver.vertices, preprocessMs: solver.preprocessMs } };
    },
    solve(module, msg) {
      if (!solver) throw new Error('no scene: send setScene first');
      const job = msg.job;
      abortAll();
      enqueue(job, msg.settings, msg.playhead ?? 0);
      startQueued(); // at once when nothing runs; else when the aborted run has stopped (poll)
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
    cancel(module, msg) {
      if (msg?.job === undefined) abortAll();
      else tokens.get(msg.job)?.abort();
      return { reply: {} };
    },
  };
}

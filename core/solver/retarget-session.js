// The page's side of on-the-fly retargeting: send a scene once, then settings on every change;
// keep a live motion that always has something to show for every frame, the reference until
// Lv0 is done, the Lv0 preview until a frame's window is solved, then the solved frames.
//
//   const session = createRetargetSession(client);
//   const info = await session.setScene(scene, { fps: 30 });   // solver frames, vertex map
//   session.onChange((live) => redraw(live));                 // after every streamed piece
//   const job = session.solve({ scale: [1.1, 0.9], ... }, { signal });  // settings (solver-input.js)
//   const report = await job.done;                             // null if cancelled
//   session.seek(frame);                                       // solve the window under the playhead next
//
// Cancellation is one token per solve, an AbortSignal: the caller's `signal` (the editor's solve
// session) joined with the session's own (aborted by the next solve, a new scene or cancel()).
// When it aborts, the worker is told to abort its side of the token (core/solver/solve-session.js,
// which stops the engine and its pthreads), job.done resolves null, and none of that job's
// events reaches `live` or a listener again.
//
// live: { frames, vertices, positions: Float32Array (metres), frameState: Uint8Array
//   (0 reference, 1 preview, 2 solved), windows: [[k0, k1], ...], windowState: Uint8Array
//   (0 pending, 1 solving, 2 solved), keyframes, job, timing: { draftMs (the first draft preview),
//   previewMs (the first final preview), lv0Ms (the whole preview), firstWindowMs, doneMs } }
import { buildSolverInput, encodeSolverInput, settingsText } from './solver-input.js';
import { solveSettings } from '../rig/solve-defaults.js';

export const FRAME_REFERENCE = 0,
  FRAME_PREVIEW = 1,
  FRAME_SOLVED = 2;

export function createRetargetSession(client) {
  let input = null;
  let live = null;
  const listeners = new Set();
  const jobs = new Map(); // job id -> { resolve, reject, signal }: the jobs whose token is not aborted
  let lastJob = 0;
  let current = null; // the AbortController of the latest solve
  const notify = () => {
    for (const cb of listeners) cb(live);
  };

  client.onSolveEvent((msg) => {
    const j = jobs.get(msg.job);
    if (!j || j.signal.aborted) return; // a cancelled solve's results never get past here
    const V3 = live.vertices * 3;
    switch (msg.event) {
      case 'started':
        live.windows = [];
        for (let i = 0; i < msg.windows.length; i += 2) live.windows.push([msg.windows[i], msg.windows[i + 1]]);
        live.windowState = new Uint8Array(live.windows.length);
        live.keyframes = Array.from(msg.keyframes);
        break;
      case 'preview':
        // frames first..last hold no solved window yet (the worker sends a preview first); a
        // draft's keyframes are not final either
        live.positions.set(msg.positions, msg.first * V3);
        live.frameState.fill(FRAME_PREVIEW, msg.first, msg.last + 1);
        if (!msg.draft)
          for (const k of live.keyframes) if (k >= msg.first && k <= msg.last) live.frameState[k] = FRAME_SOLVED;
        if (msg.draft && live.timing.draftMs === null) live.timing.draftMs = msg.ms;
        if (!msg.draft && live.timing.previewMs === null) live.timing.previewMs = msg.ms;
        break;
      case 'lv0':
        if (msg.positions) {
          live.positions.set(msg.positions);
          live.frameState.fill(FRAME_PREVIEW);
          for (const k of live.keyframes) live.frameState[k] = FRAME_SOLVED;
        }
        live.timing.lv0Ms = msg.ms;
        break;
      case 'solving':
        if (live.windowState[msg.index] !== FRAME_SOLVED) live.windowState[msg.index] = 1;
        break;
      case 'window':
        live.positions.set(msg.positions, msg.first * V3);
        live.frameState.fill(FRAME_SOLVED, msg.first, msg.last + 1);
        live.windowState[msg.index] = FRAME_SOLVED;
        if (live.timing.firstWindowMs === null) live.timing.firstWindowMs = msg.ms;
        break;
      case 'done':
        if (msg.positions) live.positions.set(msg.positions); // frames revised after their windows
        live.frameState.fill(FRAME_SOLVED);
        live.report = msg.report;
        live.timing.doneMs = msg.ms;
        jobs.delete(msg.job);
        j.resolve(msg.report);
        break;
      case 'cancelled': // the worker stopped it on its own
        jobs.delete(msg.job);
        j.resolve(null);
        return;
      case 'error':
        live.error = msg.message;
        jobs.delete(msg.job);
        j.reject(new Error(msg.message));
        break;
      default:
        return;
    }
    notify();
  });

  return {
    get input() {
      return input;
    },
    get live() {
      return live;
    },
    onChange(cb) {
      listeners.add(cb);
      return () => listeners.delete(cb);
    },

    /** Preprocesses the scene in the worker (once per scene); a solver input already built
     *  from the scene can be passed as `input`, and its encoded `bytes` (transferred to the
     *  worker: once moved they are empty, and the input is encoded again). A run in flight is cancelled. */
    async setScene(scene, { fps = 30, start, end, input: prebuilt, bytes: encoded } = {}) {
      current?.abort();
      input = prebuilt ?? buildSolverInput(scene, { fps, start, end });
      const bytes = prebuilt && encoded?.byteLength ? encoded : encodeSolverInput(input);
      const reply = await client.request('setScene', { scene: bytes }, [bytes.buffer]);
      live = null;
      return { ...reply, input };
    },

    /** Starts a solve with a settings object; the previous one is cancelled. `signal` (an
     *  AbortSignal) cancels this one when aborted. */
    solve(settings, { playhead = 0, threads, signal } = {}) {
      if (!input) throw new Error('no scene: call setScene first');
      current?.abort();
      const own = new AbortController();
      current = own;
      const token = signal ? AbortSignal.any([signal, own.signal]) : own.signal;
      const job = ++lastJob;
      // the scene's rig weights under the user's, as the CLI (core/rig/solve-defaults.js)
      const applied = solveSettings(settings, input);
      const text = settingsText({ ...applied, threads: threads ?? settings.threads, playhead: Math.round(playhead) });
      let resolve, reject;
      const done = new Promise((res, rej) => {
        resolve = res;
        reject = rej;
      });
      done.catch(() => {});
      if (token.aborted) {
        // cancelled before it started: the worker never hears of it
        resolve(null);
        return { job, started: Promise.resolve(job), done };
      }
      jobs.set(job, { resolve, reject, signal: token });
      token.addEventListener(
        'abort',
        () => {
          own.abort(); // a caller's abort ends the session's side too
          if (!jobs.delete(job)) return; // it had ended already
          resolve(null);
          client.request('cancel', { job }).catch(() => {}); // the worker may be gone
        },
        { once: true },
      );
      live = {
        job,
        frames: input.frames,
        vertices: input.vertices,
        positions: Float32Array.from(input.positions),
        frameState: new Uint8Array(input.frames),
        windows: [],
        windowState: new Uint8Array(0),
        keyframes: [],
        report: null,
        error: null,
        timing: { draftMs: null, previewMs: null, lv0Ms: null, firstWindowMs: null, doneMs: null },
      };
      notify();
      const started = client.request('solve', { job, settings: text, playhead: Math.round(playhead) }).then(
        () => job,
        (e) => {
          jobs.delete(job);
          reject(e);
          throw e;
        },
      );
      started.catch(() => {});
      return { job, started, done };
    },

    seek(frame) {
      return client.request('playhead', { frame: Math.round(frame) });
    },
    /** FD and CS reconstruction error (eq. 4) for each keyframe count: { counts, fd, cs }. */
    keyframeCurve(counts) {
      return client.request('keyframeCurve', { counts });
    },
    /** The interaction mesh of a solver frame (scene vertices, then ground points). */
    async meshEdges(frame) {
      return (await client.request('sceneMeshEdges', { frame: Math.round(frame) })).edges;
    },
    /** Cancels the solve in flight (as aborting its signal does). */
    cancel() {
      current?.abort();
    },
  };
}

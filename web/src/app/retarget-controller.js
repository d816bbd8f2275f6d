// Drives the retarget session for the page: one scene at a time, a new solve on every
// settings change (the session cancels the run in flight), reprioritised on seeks. Listeners
// get the live result after every streamed piece. No React here.
//
//   const rc = createRetargetController(client, { threads, onState });
//   rc.setScene(scene, input?)  -> Promise<{ input, frames, vertices, preprocessMs }>
//                                  (input: the scene's solver input when the caller built it)
//   rc.solve(settings, playhead)   starts a run (settings object, solver-input.js)
//   rc.seek(frame)                 solve the window under the playhead next
// onState({ phase: 'idle'|'preprocessing'|'solving'|'done'|'error', input, live, error, settings (the run's), ... })
// A run's streamed pieces reach onState at once when they change the frame under the playhead (a
// drag's result is never held back), and the others at most every LIVE_EMIT_MS, the latest at the
// end of each interval; the run's end (report or error) at once. The page renders per onState, and
// a 10-minute take streams some 2,800 pieces: one render each kept the page's thread busy for 6.7 s
// of a 9.2 s solve, a core the solver's threads did not have (BENCHMARKS.md, "A long take's pieces
// reach the page ten times a second").
import { createRetargetSession } from '../../../core/solver/retarget-session.js';

export const LIVE_EMIT_MS = 100;

export function createRetargetController(client, { threads, onState }) {
  const session = createRetargetSession(client);
  let state = { phase: 'idle', input: null, live: null, error: null, sceneId: 0, solveStartedAt: 0, version: 0 };
  // the solve session's token: one AbortController per solve, handed to the session (which hands
  // it on to the worker, the engine and its pthreads); aborted by the next solve, a new scene or
  // dispose. What a solve streams reaches onState only while its token stands.
  let solveToken = null;
  let sceneToken = null; // the same for the scene being preprocessed: a newer scene aborts it
  let scenes = 0;
  let pendingSolve = null; // { settings, playhead } asked for while a scene is loading
  const life = new AbortController(); // dispose() aborts it

  const emit = (patch) => {
    state = { ...state, ...patch, version: state.version + 1 };
    if (!life.signal.aborted) onState(state);
  };

  let liveAt = -Infinity; // when the run's last piece reached onState
  let liveTimer = null; // the pending emit of the run's latest piece
  let playheadFrame = 0; // the frame the run solves first (solve, seek)
  let playheadState = -1; // its state (retarget-session.js: none, preview, solved) at the last emit
  const stateAtPlayhead = (live) => live?.frameState?.[playheadFrame] ?? -1;
  const emitLive = (live) => {
    liveAt = performance.now();
    playheadState = stateAtPlayhead(live);
    emit({ live, phase: live.report ? 'done' : live.error ? 'error' : 'solving', error: live.error ?? null });
  };
  const dropPendingLive = () => {
    clearTimeout(liveTimer);
    liveTimer = null;
  };

  session.onChange((live) => {
    if (!live || !solveToken || solveToken.signal.aborted) return;
    const wait = liveAt + LIVE_EMIT_MS - performance.now();
    const atPlayhead = stateAtPlayhead(live) !== playheadState;
    if (live.report || live.error || atPlayhead || wait <= 0) {
      dropPendingLive();
      emitLive(live);
    } else if (!liveTimer) {
      const token = solveToken;
      liveTimer = setTimeout(() => {
        liveTimer = null;
        if (solveToken === token && !token.signal.aborted) emitLive(session.live);
      }, wait);
    }
  });

  function stopRun() {
    solveToken?.abort();
    solveToken = null;
    dropPendingLive();
    liveAt = -Infinity; // the next run's first piece goes at once
    playheadState = -1;
  }

  function startSolve(settings, playhead) {
    stopRun();
    playheadFrame = playhead;
    const token = new AbortController();
    const { signal } = token;
    const job = session.solve(settings, { playhead, threads, signal: AbortSignal.any([signal, life.signal]) });
    solveToken = token; // after solve(): its first notify is the empty live, emitted below
    emit({ phase: 'solving', live: session.live, error: null, solveStartedAt: performance.now(), settings });
    const failed = (e) => {
      if (!signal.aborted) emit({ phase: 'error', error: e.message });
    };
    job.started.catch(failed);
    job.done.catch(failed);
  }

  return {
    session,
    get state() {
      return state;
    },
    async setScene(scene, prebuiltInput) {
      sceneToken?.abort();
      const token = new AbortController();
      sceneToken = token;
      const { signal } = token;
      const id = ++scenes;
      pendingSolve = null;
      emit({
        phase: 'preprocessing',
        scene,
        input: null,
        live: null,
        error: null,
        preprocessStartedAt: performance.now(),
      });
      stopRun();
      // an input from the take worker comes encoded (solver-input-client.js)
      const p = session.setScene(scene, { fps: 30, input: prebuiltInput, bytes: prebuiltInput?.bytes });
      const input = session.input; // built synchronously, before the worker preprocesses
      emit({ input });
      try {
        const info = await p;
        if (signal.aborted) return null;
        emit({ phase: 'idle', sceneId: id, preprocessMs: info.preprocessMs });
        if (pendingSolve) {
          const { settings, playhead } = pendingSolve;
          pendingSolve = null;
          startSolve(settings, playhead);
        }
        return info;
      } catch (e) {
        if (!signal.aborted) emit({ phase: 'error', error: e.message });
        throw e;
      }
    },
    solve(settings, playhead = 0) {
      if (state.phase === 'preprocessing' || !state.input) {
        pendingSolve = { settings, playhead };
        return;
      }
      startSolve(settings, playhead);
    },
    seek(frame) {
      playheadFrame = frame;
      playheadState = stateAtPlayhead(session.live);
      if (solveToken) session.seek(frame).catch(() => {});
    },
    keyframeCurve(counts) {
      return session.keyframeCurve(counts);
    },
    meshEdges(frame) {
      return session.meshEdges(frame);
    },
    dispose() {
      life.abort(); // the run in flight with it (its token follows life's)
      sceneToken?.abort();
      dropPendingLive();
    },
  };
}

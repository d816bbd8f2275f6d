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
import { createRetargetSession } from '../../../core/solver/retarget-session.js';

export function createRetargetController(client, { threads, onState }) {
  const session = createRetargetSession(client);
  let state = { phase: 'idle', input: null, live: null, error: null, sceneId: 0, solveStartedAt: 0, version: 0 };
  let currentJob = null;
  let sceneToken = 0;
  let pendingSolve = null; // { settings, playhead } asked for while a scene is loading
  let disposed = false;

  const emit = (patch) => {
    state = { ...state, ...patch, version: state.version + 1 };
    if (!disposed) onState(state);
  };

  session.onChange((live) => {
    if (!live || !currentJob || live.job !== currentJob.job) return;
    emit({ live, phase: live.report ? 'done' : live.error ? 'error' : 'solving', error: live.error ?? null });
  });

  async function stopRun() {
    const job = currentJob;
    currentJob = null;
    if (!job) return;
    try {
      await session.cancel();
    } catch {
      /* the worker may be gone */
    }
    try {
      await job.done;
    } catch {
      /* an error ends it too */
    }
  }

  function startSolve(settings, playhead) {
    const job = session.solve(settings, { playhead, threads });
    currentJob = job;
    emit({ phase: 'solving', live: session.live, error: null, solveStartedAt: performance.now(), settings });
    job.started.catch((e) => {
      if (currentJob === job) emit({ phase: 'error', error: e.message });
    });
    job.done.catch((e) => {
      if (currentJob === job) emit({ phase: 'error', error: e.message });
    });
  }

  return {
    session,
    get state() {
      return state;
    },
    async setScene(scene, prebuiltInput) {
      const token = ++sceneToken;
      pendingSolve = null;
      emit({
        phase: 'preprocessing',
        scene,
        input: null,
        live: null,
        error: null,
        preprocessStartedAt: performance.now(),
      });
      await stopRun();
      if (token !== sceneToken) return null;
      const p = session.setScene(scene, { fps: 30, input: prebuiltInput });
      const input = session.input; // built synchronously, before the worker preprocesses
      emit({ input });
      try {
        const info = await p;
        if (token !== sceneToken) return null;
        emit({ phase: 'idle', sceneId: token, preprocessMs: info.preprocessMs });
        if (pendingSolve) {
          const { settings, playhead } = pendingSolve;
          pendingSolve = null;
          startSolve(settings, playhead);
        }
        return info;
      } catch (e) {
        if (token === sceneToken) emit({ phase: 'error', error: e.message });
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
      if (currentJob) session.seek(frame).catch(() => {});
    },
    keyframeCurve(counts) {
      return session.keyframeCurve(counts);
    },
    meshEdges(frame) {
      return session.meshEdges(frame);
    },
    dispose() {
      disposed = true;
      stopRun();
    },
  };
}

// The solve session as the page shows it: the retarget session (useRetarget) on the current
// scene, or a share's stored result while the document still holds it. -> { rt, live (the
// positions shown: stored or streamed, null when they do not belong to this input), stored,
// finished (a result of the document as it is now: what Share may send), underway }.
import { useEffect, useMemo } from 'react';
import { useRetarget } from './useRetarget.js';

/** A share's stored result as a finished live result, when it fits the solver input. */
export function storedLive(share, input) {
  const r = share?.result;
  if (
    !r ||
    !input ||
    r.frames !== input.frames ||
    r.vertices !== input.vertices ||
    r.positions.length !== input.frames * input.vertices * 3
  )
    return null;
  const windows = Array.isArray(share.run?.windows) ? share.run.windows : [];
  return {
    job: 0,
    stored: true,
    frames: r.frames,
    vertices: r.vertices,
    positions: r.positions,
    frameState: new Uint8Array(r.frames).fill(2),
    windows,
    windowState: new Uint8Array(windows.length).fill(2),
    keyframes: Array.isArray(share.run?.keyframes) ? share.run.keyframes : [],
    report: share.run?.report ?? null,
    error: null,
    timing: { lv0Ms: null, firstWindowMs: null, doneMs: null },
  };
}

export function useSolveResult({ solver, scene, input, settings, playheadRef, share, holding, release, setMessage }) {
  const rt = useRetarget({ solver, scene, input, settings, playheadRef, hold: holding });
  const stored = useMemo(() => (holding ? storedLive(share, input) : null), [holding, share, input]);
  useEffect(() => {
    if (!holding || !input || stored) return;
    setMessage({ tone: 'bad', text: 'The stored result does not fit the shared clips; solving them again.' });
    release();
  }, [holding, input, stored, setMessage, release]);
  const mine = rt.scene === scene && rt.input === input;
  const rtLive = mine && rt.live && rt.live.vertices === input?.vertices ? rt.live : null;
  const live = holding ? stored : rtLive;
  const finished = holding ? !!stored?.report : !!(rtLive?.report && rt.phase === 'done' && rt.upToDate);
  const underway =
    !finished &&
    !!scene &&
    solver.state !== 'error' &&
    rt.phase !== 'error' &&
    (solver.state === 'loading' ||
      rt.phase === 'preprocessing' ||
      rt.phase === 'solving' ||
      (!holding && !rt.upToDate));
  const resolve = holding ? release : rt.resolve;
  // 'done' only for this scene's, input's and settings' result: a finished run of the ones before a
  // change still in its debounce is 'queued' (the page's data-solve-phase, which tests wait on)
  const phase = rt.scene !== scene ? 'idle' : rt.phase === 'done' && !holding && !finished ? 'queued' : rt.phase;
  return { rt, live, stored, finished, underway, resolve, phase };
}

// The one task the progress bar shows (ProgressBar shows it after half a second): an export, a
// share, reading files or rigs, fitting motions, preprocessing, or the solve (15 % for Lv0,
// the rest by solved windows).
export function progressTask({ others, phase, live, solveStartedAt, preprocessStartedAt }) {
  const task = others.find(Boolean);
  if (task) return task;
  if (phase === 'preprocessing') {
    return { label: 'Preprocessing the scene', fraction: null, since: preprocessStartedAt ?? 0 };
  }
  if (phase === 'solving' && live) {
    const windows = live.windows.length;
    const solved = live.windowState.reduce((n, s) => n + (s === 2 ? 1 : 0), 0);
    return {
      label: 'Solving',
      since: solveStartedAt,
      fraction: (live.timing.lv0Ms !== null ? 0.15 : 0) + 0.85 * (windows ? solved / windows : 0),
    };
  }
  return null;
}

/** The frame's state for the badge: 'solved', 'preview' (Lv0) or 'original'. */
export function frameStateAt(live, frame, frameCount) {
  const code = live?.frameState?.[Math.min(frame, frameCount - 1)];
  return code === 2 ? 'solved' : code === 1 ? 'preview' : 'original';
}

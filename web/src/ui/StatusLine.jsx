// The header's status: only what needs attention (not cross-origin isolated, the solver still
// loading, an error), and the "About" button that opens the engine's full state. The data
// attributes keep the engine's state for tests and tools.
function Item({ tone, children, ...rest }) {
  return (
    <span className={`status-item status-${tone}`} {...rest}>
      <i className="dot" aria-hidden="true" />
      {children}
    </span>
  );
}

/** "duet-engine 0.1.0 (wasm, pthreads, ...)" -> "duet-engine 0.1.0"; the rest is in the tooltip. */
export function shortVersion(version) {
  return String(version ?? '').replace(/\s*\(.*$/, '');
}

export function StatusLine({ isolated, solver, sceneError, meshError, solveError, onAbout }) {
  return (
    <div
      className="status-line"
      role="status"
      aria-live="polite"
      data-isolated={String(isolated)}
      data-solver-state={solver.state}
      data-solver-version={solver.version ?? ''}
      data-solver-threads={solver.threads ?? ''}
    >
      {!isolated && <Item tone="bad">Not cross-origin isolated: WASM threads unavailable</Item>}
      {solver.state === 'loading' && <Item tone="wait">Solver loading…</Item>}
      {solver.state === 'error' && <Item tone="bad">Solver error: {solver.error}</Item>}
      {sceneError && <Item tone="bad">Scene error: {sceneError}</Item>}
      {meshError && <Item tone="bad">Mesh error: {meshError}</Item>}
      {solveError && <Item tone="bad">Solve error: {solveError}</Item>}
      <button
        type="button"
        className="small-button about-button"
        onClick={onAbout}
        title="What Duet does, the method, the engine, credits and licence"
      >
        About
      </button>
    </div>
  );
}

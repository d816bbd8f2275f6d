// One line of system state: cross-origin isolation, solver module version and threads, errors.
function Item({ tone, children, ...rest }) {
  return <span className={`status-item status-${tone}`} {...rest}><i className="dot" aria-hidden="true" />{children}</span>;
}

/** "duet-engine 0.1.0 (wasm, pthreads, ...)" -> "duet-engine 0.1.0"; the rest is in the tooltip. */
export function shortVersion(version) {
  return String(version ?? '').replace(/\s*\(.*$/, '');
}

export function StatusLine({ isolated, solver, sceneError, meshError, solveError }) {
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
      <Item tone={isolated ? 'ok' : 'bad'}>{isolated ? 'Cross-origin isolated' : 'Not cross-origin isolated: WASM threads unavailable'}</Item>
      {solver.state === 'loading' && <Item tone="wait">Solver loading…</Item>}
      {solver.state === 'ready' && (
        <Item tone="ok" title={solver.version} data-testid="solver-version">
          WASM {shortVersion(solver.version)} · {solver.threads} thread{solver.threads === 1 ? '' : 's'}
        </Item>
      )}
      {solver.state === 'error' && <Item tone="bad">Solver error: {solver.error}</Item>}
      {sceneError && <Item tone="bad">Scene error: {sceneError}</Item>}
      {meshError && <Item tone="bad">Mesh error: {meshError}</Item>}
      {solveError && <Item tone="bad">Solve error: {solveError}</Item>}
    </div>
  );
}

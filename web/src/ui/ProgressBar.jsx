// A progress bar for work that has taken longer than half a second: { label, fraction (0..1 or
// null for indeterminate), since (performance.now() when it started) }. It keeps the idle strip's
// height in the layout and hangs over the top of the workspace while shown: the view under it
// does not move (a joint pressed while a task starts stays under the pointer).
import { useEffect, useState } from 'react';

const DELAY_MS = 500;

export function ProgressBar({ task }) {
  const since = task ? task.since : null; // a new task (or stage) keeps its start
  const [shownFor, setShownFor] = useState(null); // the start of the task that has waited long enough
  useEffect(() => {
    if (since === null) return undefined;
    const t = setTimeout(() => setShownFor(since), Math.max(0, DELAY_MS - (performance.now() - since)));
    return () => clearTimeout(t);
  }, [since]);
  // data-waiting: the task under way that has not been shown yet (tests tell "too short to show" from "frozen")
  if (!task || shownFor !== since)
    return <div className="progress idle" aria-hidden="true" data-waiting={task?.label ?? undefined} />;
  const pct = task.fraction === null || task.fraction === undefined ? null : Math.round(100 * task.fraction);
  return (
    <div
      className="progress"
      role="progressbar"
      aria-label={task.label}
      aria-valuemin={0}
      aria-valuemax={100}
      aria-valuenow={pct ?? undefined}
      data-testid="progress"
    >
      <div className="progress-panel">
        <div
          className={`progress-fill${pct === null ? ' indeterminate' : ''}`}
          style={pct === null ? undefined : { width: `${pct}%` }}
        />
        <span className="progress-label">
          {task.label}
          {pct !== null ? ` ${pct}%` : '…'}
        </span>
      </div>
    </div>
  );
}

// How many threads a solve in the page may use: the module's pool, but one core fewer than the
// machine has, so the page's render loop (the main thread) always has a core of its own while a
// solve runs (on a 2-core machine a 2-thread solve left playback under 1 frame/s; issue #17).
// The CLI and the batch workers have no render loop and use every core.

/** solveThreads(pool, cores) -> threads in 1..pool, at most cores - 1. */
export function solveThreads(pool, cores) {
  const n = Math.max(1, Math.floor(pool) || 1);
  const c = Math.floor(cores) || 0;
  return c > 1 ? Math.min(n, c - 1) : 1;
}

// How long the editor waits before it re-solves a settings change (SPDX-License-Identifier:
// GPL-3.0-or-later). A slider sends a stream of changes, so they wait for a short debounce and
// the stream costs one solve; a posture edit's release (a new target, a new or deleted edit) is
// one event the user waits on, and a debounce would be pure latency before its solve (issue
// #14, part 2: release to the shown window under 50 ms), so it solves at once. A stale solve
// still in flight is cancelled by the next one either way (the solver worker's solve session).

export const SETTINGS_DEBOUNCE_MS = 120;

const editKey = (e) => `${e.vertex}@${e.frame}`;
const withoutEdits = (s) => JSON.stringify({ ...s, edits: undefined });

/**
 * postureEditOnly(previous, next): true when the solver settings differ only in their posture
 * edits' targets, or by edits added or removed; an edit's fade or weight changed (a slider in the
 * edit list) or any other setting is not.
 */
export function postureEditOnly(previous, next) {
  if (!previous || !next || withoutEdits(previous) !== withoutEdits(next)) return false;
  const before = new Map((previous.edits ?? []).map((e) => [editKey(e), e]));
  let changed = (previous.edits ?? []).length !== (next.edits ?? []).length;
  for (const e of next.edits ?? []) {
    const old = before.get(editKey(e));
    if (!old) {
      changed = true;
      continue;
    }
    if (old.fadeIn !== e.fadeIn || old.fadeOut !== e.fadeOut || (old.weight || 0) !== (e.weight || 0)) return false;
    if (old.target.some((v, k) => v !== e.target[k])) changed = true;
  }
  return changed;
}

/** The wait before solving `next` when `previous` was the settings before the change (ms). */
export function solveDelay(previous, next) {
  return postureEditOnly(previous, next) ? 0 : SETTINGS_DEBOUNCE_MS;
}

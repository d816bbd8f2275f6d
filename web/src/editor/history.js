// Undo/redo over immutable editor documents. No React here.
//   let h = createHistory(doc);
//   h = pushHistory(h, next, { key: 'scale:0' });  // same key within COALESCE_MS: one step
//   h = undo(h); h = redo(h);
// A slider drag sends many changes with one key; they coalesce into a single undo step.

export const COALESCE_MS = 800;

export function createHistory(present) {
  return { past: [], present, future: [], lastKey: null, lastTime: 0 };
}

export function pushHistory(h, next, { key = null, now = Date.now() } = {}) {
  if (next === h.present) return h;
  const coalesce = key !== null && key === h.lastKey && now - h.lastTime < COALESCE_MS && h.past.length > 0;
  return {
    past: coalesce ? h.past : [...h.past, h.present].slice(-200),
    present: next,
    future: [],
    lastKey: key,
    lastTime: now,
  };
}

/** Replaces the present without an undo step (e.g. a new scene resets the document). */
export function resetHistory(present) {
  return createHistory(present);
}

export function undo(h) {
  if (!h.past.length) return h;
  return {
    past: h.past.slice(0, -1),
    present: h.past[h.past.length - 1],
    future: [h.present, ...h.future],
    lastKey: null,
    lastTime: 0,
  };
}

export function redo(h) {
  if (!h.future.length) return h;
  return { past: [...h.past, h.present], present: h.future[0], future: h.future.slice(1), lastKey: null, lastTime: 0 };
}

export const canUndo = (h) => h.past.length > 0;
export const canRedo = (h) => h.future.length > 0;

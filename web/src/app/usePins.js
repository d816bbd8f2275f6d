// Pinned contacts in the view (core/editor/document.js pins; the solver's pin term,
// wasm/src/solver/terms/pin_contact_term.h): "Pin to…" with a joint selected starts picking, and the
// next joint picked in the view (another one) makes the pin over one second from the playhead; picking
// nothing cancels. While picking, the view's joint picks go here instead of to the posture edits.
// Cleared on a new project.
import { useCallback } from 'react';
import { useKeyedState } from './useKeyed.js';

/** The frames a new pin covers: one second from the playhead, within the clip. */
export function newPinRange(frame, fps, frameCount) {
  const last = Math.max(0, frameCount - 1);
  const from = Math.min(Math.max(0, frame), last);
  return { from, to: Math.min(last, from + Math.max(1, Math.round(fps))) };
}

export function usePins({ projectId, input, selection, dispatch, playheadRef, fps, frameCount, onSelectJoint }) {
  const [picking, setPicking] = useKeyedState(null, projectId); // the pin's first end while its second is picked
  const end = useCallback(
    (sel) => sel && input && { ...sel, vertex: input.vertexInfo.jointToVertex[sel.character][sel.joint] },
    [input],
  );
  const start = useCallback(() => setPicking(end(selection)), [end, selection, setPicking]);
  const cancel = useCallback(() => setPicking(null), [setPicking]);
  const pick = useCallback(
    (sel) => {
      const b = end(sel);
      setPicking(null);
      if (!b || b.vertex === picking.vertex) return;
      const range = newPinRange(playheadRef.current, fps, frameCount);
      dispatch({ type: 'addPin', pin: { id: Date.now(), a: picking, b, ...range } });
      onSelectJoint(sel);
    },
    [end, picking, playheadRef, fps, frameCount, dispatch, onSelectJoint, setPicking],
  );
  return { picking, start, cancel, onSelectJoint: picking ? pick : onSelectJoint };
}

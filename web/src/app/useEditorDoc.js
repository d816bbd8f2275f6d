// The editor document with undo/redo (core/editor/document.js, web/src/editor/history.js). A new project resets it.
import { useCallback, useReducer } from 'react';
import { createHistory, pushHistory, undo, redo, canUndo, canRedo } from '../editor/history.js';
import { editorReducer } from '../../../core/editor/document.js';

function reduce(h, a) {
  switch (a.kind) {
    case 'reset':
      return createHistory(a.doc);
    case 'undo':
      return undo(h);
    case 'redo':
      return redo(h);
    default:
      return h.present ? pushHistory(h, editorReducer(h.present, a.action), { key: a.key ?? null }) : h;
  }
}

export function useEditorDoc() {
  const [history, send] = useReducer(reduce, null, () => createHistory(null));
  const dispatch = useCallback((action, key) => send({ kind: 'edit', action, key }), []);
  const reset = useCallback((doc) => send({ kind: 'reset', doc }), []);
  const doUndo = useCallback(() => send({ kind: 'undo' }), []);
  const doRedo = useCallback(() => send({ kind: 'redo' }), []);
  return {
    doc: history.present,
    dispatch,
    reset,
    undo: doUndo,
    redo: doRedo,
    canUndo: canUndo(history),
    canRedo: canRedo(history),
    steps: history.past.length,
  };
}

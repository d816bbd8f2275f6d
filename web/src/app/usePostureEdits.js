// Posture edits in the view: the selected joint and edit, picking a joint (selects the edit at
// the playhead, if any), dragging one (adds an edit at the playhead or moves the one there,
// with the document's default fades), choosing an edit in the list. Cleared on a new project.
import { useCallback, useLayoutEffect, useRef } from 'react';
import { useKeyedState } from './useKeyed.js';

export function usePostureEdits({ projectId, input, edits, dispatch, playheadRef }) {
  const [selection, setSelection] = useKeyedState(null, projectId);
  const [chosenEdit, setSelectedEdit] = useKeyedState(null, projectId);
  // an undone or deleted edit is no longer selected
  const selectedEdit = chosenEdit !== null && edits.some((e) => e.id === chosenEdit) ? chosenEdit : null;
  if (chosenEdit !== selectedEdit) setSelectedEdit(null);
  const editsRef = useRef(edits); // the edits the callbacks below see, without new callbacks per edit
  useLayoutEffect(() => {
    editsRef.current = edits;
  }, [edits]);

  const onSelectJoint = useCallback(
    (sel) => {
      setSelection(sel);
      const f = playheadRef.current;
      const e =
        sel && editsRef.current.find((x) => x.character === sel.character && x.joint === sel.joint && x.frame === f);
      setSelectedEdit(e ? e.id : null);
    },
    [playheadRef, setSelection, setSelectedEdit],
  );

  const onDragJoint = useCallback(
    ({ character, joint, position }) => {
      if (!input) return;
      const vertex = input.vertexInfo.jointToVertex[character][joint];
      const f = playheadRef.current;
      const existing = editsRef.current.find((e) => e.vertex === vertex && e.frame === f);
      if (existing) {
        dispatch({ type: 'updateEdit', id: existing.id, patch: { target: position } });
        setSelectedEdit(existing.id);
      } else {
        const id = Date.now();
        dispatch({ type: 'addEdit', edit: { id, character, joint, vertex, frame: f, target: position } });
        setSelectedEdit(id);
      }
    },
    [input, dispatch, playheadRef, setSelectedEdit],
  );

  const selectEdit = useCallback(
    (id) => {
      setSelectedEdit(id);
      const e = editsRef.current.find((x) => x.id === id);
      if (e) setSelection({ character: e.character, joint: e.joint });
    },
    [setSelection, setSelectedEdit],
  );
  const deselect = useCallback(() => onSelectJoint(null), [onSelectJoint]);
  return { selection, selectedEdit, onSelectJoint, onDragJoint, selectEdit, deselect };
}

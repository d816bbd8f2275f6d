// The editor document of the project being edited: a new project starts a fresh document (and
// undo history) at the project's starting scales; a shared one rebuilds the share's document and
// holds its stored result (nothing is solved) until release() or a change of the geometry or
// the settings. -> { editor (useEditorDoc), doc (null until it belongs to this project),
// holding, release() }.
import { useCallback, useEffect, useMemo } from 'react';
import { useKeyedState } from './useKeyed.js';
import { useEditorDoc } from './useEditorDoc.js';
import { initialDocument, documentFromShare, sceneKey, solverSettings } from '../../../core/editor/document.js';

const holdKeyOf = (doc) => `${sceneKey(doc)}#${JSON.stringify(solverSettings(doc))}`;

export function useProjectDocument({ project, setMessage }) {
  const editor = useEditorDoc();
  const { reset } = editor;
  // share and scales are set with the project (a new id), so listing them re-runs nothing extra
  const { id, characters, share, scales } = project;
  // the project's starting document (a share's rebuilt, or the defaults with why it is not)
  const start = useMemo(() => {
    if (!characters) return null;
    const fresh = initialDocument({ characters }, id, { scales });
    if (!share) return { doc: fresh, error: null };
    try {
      return { doc: documentFromShare({ characters }, share.doc, id), error: null };
    } catch (e) {
      return { doc: fresh, error: String(e?.message ?? e) };
    }
  }, [id, characters, share, scales]);
  useEffect(() => {
    if (!start) return;
    if (start.error)
      setMessage({
        tone: 'bad',
        text: 'The shared document does not fit its clips; opened them with the defaults.',
        detail: start.error,
      });
    reset(start.doc);
  }, [start, reset, setMessage]);

  // the stored result is held from the start of a shared project until release() or the first
  // change of the scene geometry or the settings (kept let go, even if an undo comes back)
  const [released, setReleased] = useKeyedState(false, start);
  const doc = editor.doc && editor.doc.projectId === id ? editor.doc : null;
  // memoised: the page re-renders on every frame of playback, the keys change with the documents
  const docKey = useMemo(() => (doc ? holdKeyOf(doc) : ''), [doc]);
  const holdKey = useMemo(() => (share?.result && start ? holdKeyOf(start.doc) : null), [share?.result, start]);
  const holding = !released && holdKey !== null && !!doc && holdKey === docKey;
  if (!released && holdKey !== null && doc && holdKey !== docKey) setReleased(true);
  const release = useCallback(() => setReleased(true), [setReleased]);
  return { editor, doc, holding, release };
}

// The editor document of the project being edited: a new project starts a fresh document (and
// undo history) at the project's starting scales; a shared one rebuilds the share's document and
// holds its stored result (nothing is solved) until release() or a change of the geometry or
// the settings. -> { editor (useEditorDoc), doc (null until it belongs to this project),
// holding, release() }.
import { useCallback, useEffect, useState } from 'react';
import { useEditorDoc } from './useEditorDoc.js';
import { initialDocument, documentFromShare, sceneKey, solverSettings } from '../../../core/editor/document.js';

const holdKeyOf = (doc) => `${sceneKey(doc)}#${JSON.stringify(solverSettings(doc))}`;

export function useProjectDocument({ project, setMessage }) {
  const editor = useEditorDoc();
  const { reset } = editor;
  const [hold, setHold] = useState(null); // { projectId, key } while the stored result is shown
  // share and scales are set with the project (a new id), so listing them re-runs nothing extra
  const { id, characters, share, scales } = project;
  useEffect(() => {
    if (!characters) return;
    let d = initialDocument({ characters }, id, { scales });
    if (share) {
      try {
        d = documentFromShare({ characters }, share.doc, id);
      } catch (e) {
        setMessage({
          tone: 'bad',
          text: 'The shared document does not fit its clips; opened them with the defaults.',
          detail: String(e?.message ?? e),
        });
      }
    }
    reset(d);
    setHold(share?.result ? { projectId: id, key: holdKeyOf(d) } : null);
  }, [id, characters, share, scales, reset, setMessage]);

  const doc = editor.doc && editor.doc.projectId === id ? editor.doc : null;
  const docKey = doc ? holdKeyOf(doc) : '';
  const holding = !!(hold && doc && hold.projectId === id && hold.key === docKey);
  // any change of the scene geometry or the settings lets go of the stored result
  useEffect(() => {
    if (hold && doc && hold.projectId === id && hold.key !== docKey) setHold(null);
  }, [hold, doc, docKey, id]);
  const release = useCallback(() => setHold(null), []);
  return { editor, doc, holding, release };
}

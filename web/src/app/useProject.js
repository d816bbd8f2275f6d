// The clips being edited: the demo scene or files the user opened. A bad file leaves the
// current project as it was and sets `message` (which file, what is wrong).
import { useCallback, useEffect, useState } from 'react';
import { loadSceneManifest } from './demo-scene.js';
import { loadClipFiles } from '../editor/clip-files.js';

export function useProject() {
  const [project, setProject] = useState({ state: 'loading', characters: null, files: [], title: '', error: null, id: 0 });
  const [message, setMessage] = useState(null);
  const [busy, setBusy] = useState(null); // { label, since } while reading

  const loadDemo = useCallback(async () => {
    setBusy({ label: 'Loading the demo scene', since: performance.now() });
    try {
      const { scene, manifest, files } = await loadSceneManifest();
      setProject((p) => ({ state: 'ready', characters: scene.characters, files, title: manifest.name ?? 'Demo', error: null, id: p.id + 1 }));
      setMessage(null);
    } catch (e) {
      setProject((p) => (p.characters ? p : { ...p, state: 'error', error: e?.message ?? String(e) }));
      setMessage({ tone: 'bad', text: `Could not load the demo scene: ${e?.message ?? e}` });
    } finally { setBusy(null); }
  }, []);

  const openFiles = useCallback(async (fileList) => {
    const files = Array.from(fileList ?? []);
    if (!files.length) return;
    setBusy({ label: `Reading ${files.length} file${files.length > 1 ? 's' : ''}`, since: performance.now() });
    try {
      const { characters, files: kept, errors } = await loadClipFiles(files);
      if (errors.length) {
        setMessage({ tone: 'bad', text: errors.join('\n') });
        return;
      }
      setProject((p) => ({ state: 'ready', characters, files: kept, title: files.map((f) => f.name).join(' + '), error: null, id: p.id + 1 }));
      setMessage({ tone: 'ok', text: `Opened ${files.map((f) => f.name).join(', ')}` });
    } finally { setBusy(null); }
  }, []);

  useEffect(() => { loadDemo(); }, [loadDemo]);

  return { project, message, setMessage, busy, loadDemo, openFiles };
}

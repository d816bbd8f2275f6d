// The clips being edited: the demo scene, files the user opened, or a shared result (/s/<id>).
// A bad file leaves the current project as it was and sets `message` (which file, what is
// wrong). A share that cannot be loaded says why and falls back to the demo.
// project.scales: the document's starting scales (the demo's; null: 1 each).
// project.share (only for a shared result): { id, url, doc: { characters, settings, edits, pins },
//   result: { frames, vertices, positions: Float32Array } | null, run: { report, windows, keyframes },
//   targets, props (the shared scene.props, JSON) }
import { useCallback, useEffect, useRef, useState } from 'react';
import { loadSceneManifest, DEMO_SCALES } from './demo-scene.js';
import { loadClipFiles } from '../editor/clip-files.js';
import { loadShare, shareIdFromPath } from '../../../core/share/share-api.js';

/** Leaves a /s/<id> address once the page shows something else (the demo, opened files). */
function leaveSharePath() {
  if (typeof window !== 'undefined' && shareIdFromPath(window.location.pathname))
    window.history.replaceState(null, '', '/');
}

/** A share as the editor needs it: the clips read as opening files does, the document's parts. */
export async function readShare(id) {
  const share = await loadShare(id);
  const asFiles = share.files.map((f) => ({ name: f.name, arrayBuffer: async () => f.bytes.slice().buffer }));
  const scene = share.scene ?? {};
  const { characters, files, errors, takeInfo } = await loadClipFiles(asFiles, { takes: scene.takes ?? {} });
  if (errors.length) throw new Error(errors.join('; '));
  return {
    characters,
    files,
    title: scene.title || files.map((f) => f.name).join(' + '),
    takes: scene.takes ?? {},
    takeInfo,
    share: {
      id,
      url: share.url ?? `/s/${id}`,
      doc: { characters: scene.characters, settings: share.settings, edits: share.edits, pins: scene.pins },
      result: share.result,
      run: { report: scene.report ?? null, windows: scene.windows ?? [], keyframes: scene.keyframes ?? [] },
      // the scene's props as shared (core/share/share-props.js; useProps checks and reads them)
      props: scene.props ?? null,
      // the performers' own characters: { file, bytes, mapping } per character or null (useTargets reads them)
      targets: Array.isArray(scene.targets)
        ? scene.targets.map((t) =>
            t && share.rigs?.[t.rig]
              ? { file: t.file ?? share.rigs[t.rig].name, bytes: share.rigs[t.rig].bytes, mapping: t.mapping }
              : null,
          )
        : null,
    },
  };
}

/**
 * useProject({ readClip }): readClip(bytes, name, { onProgress, ...options }) -> { scene, bytes }
 * reads opened files (the solver worker's, off the page's thread; none: on this thread).
 */
export function useProject({ readClip = null } = {}) {
  const readRef = useRef(readClip);
  readRef.current = readClip;
  const [project, setProject] = useState({
    state: 'loading',
    characters: null,
    files: [],
    title: '',
    error: null,
    id: 0,
    share: null,
    takes: {},
    takeInfo: [],
  });
  const [message, setMessage] = useState(null);
  const [busy, setBusy] = useState(null); // { label, since } while reading

  const loadDemo = useCallback(async ({ keepMessage = false } = {}) => {
    setBusy({ label: 'Loading the demo scene', since: performance.now() });
    try {
      const { scene, manifest, files } = await loadSceneManifest();
      setProject((p) => ({
        state: 'ready',
        characters: scene.characters,
        files,
        title: manifest.name ?? 'Demo',
        error: null,
        id: p.id + 1,
        share: null,
        takes: {},
        takeInfo: [],
        scales: DEMO_SCALES,
      }));
      if (!keepMessage) {
        setMessage(null);
        leaveSharePath();
      }
    } catch (e) {
      setProject((p) => (p.characters ? p : { ...p, state: 'error', error: e?.message ?? String(e) }));
      setMessage((m) => ({
        tone: 'bad',
        text: `${m && keepMessage ? `${m.text}\n` : ''}Could not load the demo scene: ${e?.message ?? e}`,
      }));
    } finally {
      setBusy(null);
    }
  }, []);

  const openFiles = useCallback(async function open(fileList, { takes = {}, said, intact = {} } = {}) {
    const files = Array.from(fileList ?? []);
    if (!files.length) return;
    const label = `Reading ${files.length} file${files.length > 1 ? 's' : ''}`,
      since = performance.now();
    setBusy({ label, since, fraction: 0 });
    try {
      const {
        characters,
        files: kept,
        problems,
        truncated,
        takeInfo,
      } = await loadClipFiles(files, {
        takes,
        intact,
        read: readRef.current ?? undefined,
        onProgress: (fraction) => setBusy({ label, since, fraction }),
      });
      const words = {
        text: problems.map((p) => p.plain).join('\n'),
        detail: problems
          .map((p) => p.detail)
          .filter(Boolean)
          .join('\n'),
      };
      // a cut-off file: offer its whole frames (with the pair's other files), open nothing yet
      if (truncated.length) {
        const more = Object.fromEntries(truncated.map((t) => [t.file, t.intactFrames]));
        const label =
          truncated.length === 1 ? `Open its ${truncated[0].intactFrames} whole frames` : 'Open their whole frames';
        const run = () => open(files, { takes, said, intact: { ...intact, ...more } });
        setMessage({ tone: 'bad', ...words, action: { label, run } });
        return;
      }
      if (!characters.length) {
        setMessage({ tone: 'bad', ...words });
        return;
      }
      const title = kept.map((f) => f.name).join(' + ');
      setProject((p) => ({
        state: 'ready',
        characters,
        files: kept,
        title,
        error: null,
        id: p.id + 1,
        share: null,
        takes,
        takeInfo,
      }));
      const cut = Object.entries(intact).map(([f, n]) => `${f}: the first ${n} frames`);
      const opened = `Opened ${kept.map((f) => f.name).join(', ')}${cut.length ? ` (${cut.join('; ')})` : ''}`;
      // one bad file of a pair does not stop the good one
      if (problems.length) {
        setMessage({ tone: 'bad', text: `${words.text}\n${opened}; the others are not open.`, detail: words.detail });
      } else setMessage({ tone: 'ok', text: said ?? opened });
      leaveSharePath();
    } finally {
      setBusy(null);
    }
  }, []);

  const openShare = useCallback(async (id) => {
    setBusy({ label: 'Loading the shared result', since: performance.now() });
    try {
      const { characters, files, title, share, takes, takeInfo } = await readShare(id);
      setProject((p) => ({
        state: 'ready',
        characters,
        files,
        title,
        error: null,
        id: p.id + 1,
        share,
        takes,
        takeInfo,
      }));
      setMessage(null);
      return true;
    } catch (e) {
      const why = e?.message ?? String(e);
      setMessage({
        tone: 'bad',
        text:
          `Could not open the shared result: ${why.replace(/^share: /, '').replace(/\.?$/, '.')} ` +
          'Showing the demo scene instead.',
      });
      return false;
    } finally {
      setBusy(null);
    }
  }, []);

  useEffect(() => {
    const path = typeof window !== 'undefined' ? window.location.pathname : '/';
    const id = shareIdFromPath(path);
    if (!id && path.startsWith('/s/')) {
      setMessage({
        tone: 'bad',
        text: `Could not open the shared result: "${path}" is not a share link. Showing the demo scene instead.`,
      });
      loadDemo({ keepMessage: true });
      return;
    }
    if (!id) {
      loadDemo();
      return;
    }
    openShare(id).then((ok) => {
      if (!ok) loadDemo({ keepMessage: true });
    });
  }, [loadDemo, openShare]);

  // another take of an FBX file: the same files read again with that take (a new document)
  const projectRef = useRef(project);
  projectRef.current = project;
  const chooseTake = useCallback(
    (file, take) => {
      const p = projectRef.current;
      const asFiles = p.files.map((f) => ({ name: f.name, arrayBuffer: async () => f.bytes.slice().buffer }));
      openFiles(asFiles, { takes: { ...p.takes, [file]: take }, said: `${file}: take "${take}"` });
    },
    [openFiles],
  );

  return { project, message, setMessage, busy, loadDemo, openFiles, chooseTake };
}

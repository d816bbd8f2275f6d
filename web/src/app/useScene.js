// Loads a scene once and derives what the viewer and the solver need from it.
import { useEffect, useMemo, useState } from 'react';
import { loadSceneManifest, DEMO_SCENE_URL } from './demo-scene.js';
import { viewerCharacters } from './viewer-data.js';
import { sceneVertices } from '../../../core/scene/vertices.js';

export function useScene(url = DEMO_SCENE_URL) {
  const [loaded, setLoaded] = useState({ state: 'loading', scene: null, manifest: null, error: null });

  useEffect(() => {
    const ctrl = new AbortController();
    setLoaded({ state: 'loading', scene: null, manifest: null, error: null });
    loadSceneManifest(url, { signal: ctrl.signal }).then(
      ({ scene, manifest }) => setLoaded({ state: 'ready', scene, manifest, error: null }),
      (e) => {
        if (!ctrl.signal.aborted)
          setLoaded({ state: 'error', scene: null, manifest: null, error: e?.message ?? String(e) });
      },
    );
    return () => ctrl.abort();
  }, [url]);

  const { scene } = loaded;
  const characters = useMemo(() => (scene ? viewerCharacters(scene) : []), [scene]);
  const vertices = useMemo(() => (scene ? sceneVertices(scene) : null), [scene]);
  return { ...loaded, characters, vertices };
}

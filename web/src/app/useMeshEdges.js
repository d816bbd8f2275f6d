// React glue for the mesh edge feed: while `enabled`, keeps `edges` close to `frame`.
// A new fetchEdges (another scene, or the solver session became ready) starts a fresh cache.
import { useEffect, useRef } from 'react';
import { createMeshEdgeFeed } from './mesh-edge-feed.js';
import { useKeyedState } from './useKeyed.js';

const NONE = { edges: null, frame: null, error: null };

export function useMeshEdges({ fetchEdges, frame, enabled }) {
  // nothing while there is no feed; a feed after none starts empty, a feed after another keeps the
  // last edges until its own come (mesh-overlay.js drops pairs that do not fit the track)
  const [result, setResult] = useKeyedState(NONE, !!fetchEdges);
  const feedRef = useRef(null);

  useEffect(() => {
    if (!fetchEdges) return undefined;
    const feed = createMeshEdgeFeed({
      fetchEdges,
      onEdges: (edges, f) => setResult({ edges, frame: f, error: null }),
      onError: (e) => setResult((r) => ({ ...r, error: e?.message ?? String(e) })),
    });
    feedRef.current = feed;
    return () => {
      feed.dispose();
      feedRef.current = null;
    };
  }, [fetchEdges, setResult]);

  useEffect(() => {
    if (enabled) feedRef.current?.want(frame);
  }, [enabled, frame, fetchEdges]);

  return fetchEdges ? result : NONE;
}

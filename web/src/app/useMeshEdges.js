// React glue for the mesh edge feed: while `enabled`, keeps `edges` close to `frame`.
// A new fetchEdges (another scene, or the solver session became ready) starts a fresh cache.
import { useEffect, useRef, useState } from 'react';
import { createMeshEdgeFeed } from './mesh-edge-feed.js';

export function useMeshEdges({ fetchEdges, frame, enabled }) {
  const [result, setResult] = useState({ edges: null, frame: null, error: null });
  const feedRef = useRef(null);

  useEffect(() => {
    if (!fetchEdges) {
      setResult({ edges: null, frame: null, error: null });
      return undefined;
    }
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
  }, [fetchEdges]);

  useEffect(() => {
    if (enabled) feedRef.current?.want(frame);
  }, [enabled, frame, fetchEdges]);

  return result;
}

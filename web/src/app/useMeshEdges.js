// React glue for the mesh edge feed: while `enabled`, keeps `edges` close to `frame`.
import { useEffect, useRef, useState } from 'react';
import { createMeshEdgeFeed } from './mesh-edge-feed.js';

export function useMeshEdges({ client, vertices, frame, enabled }) {
  const [result, setResult] = useState({ edges: null, frame: null, error: null });
  const feedRef = useRef(null);

  useEffect(() => {
    setResult({ edges: null, frame: null, error: null });
    if (!client || !vertices) return undefined;
    const feed = createMeshEdgeFeed({
      client,
      vertices,
      onEdges: (edges, f) => setResult({ edges, frame: f, error: null }),
      onError: (e) => setResult((r) => ({ ...r, error: e?.message ?? String(e) })),
    });
    feedRef.current = feed;
    return () => { feed.dispose(); feedRef.current = null; };
  }, [client, vertices]);

  useEffect(() => {
    if (enabled) feedRef.current?.want(frame);
  }, [enabled, frame, client, vertices]);

  return result;
}

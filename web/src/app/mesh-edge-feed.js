// Asks for the interaction mesh of the frames the user is looking at: at most one request in
// flight, the newest wanted frame wins, answers cached per frame. No React here.
// fetchEdges(frame) -> Promise<Uint32Array> (the solver session's preprocessed mesh, or the
// solver client's mesh of the positions shown).
const MAX_CACHED = 20000;

export function createMeshEdgeFeed({ fetchEdges, onEdges, onError }) {
  const cache = new Map();
  let busy = false;
  let wanted = null;
  let disposed = false;

  async function pump() {
    if (busy || wanted === null || disposed) return;
    const frame = wanted;
    wanted = null;
    busy = true;
    try {
      const edges = await fetchEdges(frame);
      if (cache.size >= MAX_CACHED) cache.clear();
      cache.set(frame, edges);
      if (!disposed) onEdges(edges, frame);
    } catch (e) {
      if (!disposed) onError?.(e);
    } finally {
      busy = false;
      pump();
    }
  }

  return {
    /** Show the mesh of this frame as soon as it is known. */
    want(frame) {
      if (disposed) return;
      const hit = cache.get(frame);
      if (hit) {
        wanted = null;
        onEdges(hit, frame);
        return;
      }
      wanted = frame;
      pump();
    },
    dispose() {
      disposed = true;
      cache.clear();
    },
  };
}

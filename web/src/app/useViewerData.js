// What the viewer draws of the scene and the result: the figures (the input's skeletons; a
// target's length targets make a new input with the same positions, so the figures and the
// camera stay), their joint frames from the result shown, the vertex track the overlays read,
// and the interaction mesh at the playhead (from the session once it is ready, else from the
// solver module on the input).
import { useMemo } from 'react';
import { viewerFigures, vertexTrack } from './display-track.js';
import { useMeshEdges } from './useMeshEdges.js';
import { useKeyed } from './useKeyed.js';

/** positions: the vertex track shown (the result, or null for the input); version bumps as it streams in. */
export function useViewerData({ scene, input, positions, version, solver, session, frame, meshShown }) {
  // by the input's shape, not its identity (see above)
  const figureInput = useKeyed(input, [scene, input?.frames, input?.vertices]);
  const figures = useMemo(
    () => (scene && figureInput ? viewerFigures(scene, figureInput, figureInput.positions) : []),
    [scene, figureInput],
  );
  // the live result streams into the same array: a new view per version, drawn from the vertex
  // track as it is (no copy of every frame per streamed piece)
  const shown = useMemo(() => (positions ? { positions, version } : null), [positions, version]);
  const frames = useMemo(
    () =>
      shown && scene
        ? scene.characters.map((_, c) => ({
            frames: shown.positions,
            vertexOf: input.vertexInfo.jointToVertex[c],
            stride: input.vertices,
          }))
        : null,
    [shown, scene, input],
  );
  const track = useMemo(
    () => (input ? vertexTrack(input, shown ? shown.positions : input.positions) : null),
    [input, shown],
  );

  const { ready, controller, sceneId } = session;
  const fetchEdges = useMemo(() => {
    if (ready) return (f) => controller.meshEdges(f);
    if (solver.state === 'ready' && input) {
      const ref = vertexTrack(input, input.positions);
      return (f) => solver.client.meshEdges(ref.positionsAt(f));
    }
    return null;
    // a new session (sceneId) is a fresh cache of edges
    // eslint-disable-next-line react-hooks/exhaustive-deps -- sceneId: see above
  }, [ready, controller, sceneId, solver.state, solver.client, input]);
  const mesh = useMeshEdges({ fetchEdges, frame, enabled: meshShown });
  let meshHint = null;
  if (meshShown) {
    if (solver.state !== 'ready') meshHint = solver.state === 'error' ? 'solver unavailable' : 'waiting for solver…';
    else meshHint = mesh.edges ? `${mesh.edges.length >> 1} edges · ${input?.vertices ?? 0} vertices` : 'computing…';
  }
  return { figures, frames, track, mesh, meshHint };
}

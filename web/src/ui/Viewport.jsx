// Hosts the three.js viewer in a canvas and pushes props into it (one way: props -> viewer).
// Exposes what it draws as data attributes for tests and tools:
//   data-characters, data-frame, data-mesh-edges (edges drawn now; 0 when hidden).
import { useEffect, useRef, useState } from 'react';
import { createViewer } from '../viewer/viewer.js';

export function Viewport({ characters, frame, meshVertices, meshColors, meshEdges, meshVisible }) {
  const canvasRef = useRef(null);
  const [viewer, setViewer] = useState(null);
  const [drawnEdges, setDrawnEdges] = useState(0);

  useEffect(() => {
    const v = createViewer(canvasRef.current);
    setViewer(v);
    return () => { v.dispose(); setViewer(null); };
  }, []);

  useEffect(() => { viewer?.setCharacters(characters); }, [viewer, characters]);
  useEffect(() => { viewer?.setMeshVertices(meshVertices, meshColors); }, [viewer, meshVertices, meshColors]);
  useEffect(() => { if (viewer) setDrawnEdges(viewer.setMeshEdges(meshEdges)); }, [viewer, meshEdges, meshVertices]);
  useEffect(() => { viewer?.setMeshVisible(meshVisible); }, [viewer, meshVisible]);
  useEffect(() => { viewer?.setFrame(frame); }, [viewer, frame]);

  return (
    <div
      className="viewport"
      data-characters={characters.length}
      data-frame={frame}
      data-mesh-edges={meshVisible ? drawnEdges : 0}
    >
      <canvas ref={canvasRef} className="viewport-canvas" aria-label="3D view of the characters" />
    </div>
  );
}

// The page: loads the demo scene, plays it, and overlays the interaction mesh on request.
// State lives here and flows one way into the viewer and the controls.
import { useCallback, useMemo, useState } from 'react';
import { useScene } from './useScene.js';
import { usePlayback } from './usePlayback.js';
import { useSolver } from './useSolver.js';
import { useMeshEdges } from './useMeshEdges.js';
import { useKeyboard } from './useKeyboard.js';
import { Viewport } from '../ui/Viewport.jsx';
import { Transport } from '../ui/Transport.jsx';
import { StatusLine } from '../ui/StatusLine.jsx';
import { Toggle } from '../ui/Toggle.jsx';
import { Panel } from '../ui/Panel.jsx';
import { CharacterList } from '../ui/CharacterList.jsx';

export default function App() {
  const loaded = useScene();
  const { scene, characters, vertices } = loaded;
  const fps = scene?.fps ?? 30;
  const frameCount = scene?.frameCount ?? 0;
  const playback = usePlayback({ fps, frameCount });
  const solver = useSolver();
  const [showMesh, setShowMesh] = useState(false);
  const mesh = useMeshEdges({ client: solver.client, vertices, frame: playback.frame, enabled: showMesh });
  const meshColors = useMemo(() => characters.map((c) => c.color), [characters]);

  const { seek, frame } = playback;
  const step = useCallback((d) => seek(frameCount ? (frame + d + frameCount) % frameCount : 0), [seek, frame, frameCount]);
  useKeyboard({ onToggle: playback.toggle, onStep: step });

  const isolated = typeof window !== 'undefined' && window.crossOriginIsolated === true;
  const edgeCount = mesh.edges ? mesh.edges.length >> 1 : 0;
  let meshHint = null;
  if (showMesh) {
    if (solver.state !== 'ready') meshHint = solver.state === 'error' ? 'solver unavailable' : 'waiting for solver…';
    else meshHint = mesh.edges ? `${edgeCount} edges · ${vertices?.count ?? 0} vertices` : 'computing…';
  }

  return (
    <div className="app" data-scene-state={loaded.state}>
      <header className="topbar">
        <h1 className="brand">Duet</h1>
        <span className="scene-title">
          {loaded.state === 'ready' && (loaded.manifest?.name ?? characters.map((c) => c.name).join(' + '))}
          {loaded.state === 'loading' && 'Loading demo scene…'}
        </span>
        <StatusLine isolated={isolated} solver={solver} sceneError={loaded.error} meshError={showMesh ? mesh.error : null} />
      </header>
      <main className="workspace">
        <Viewport
          characters={characters}
          frame={playback.frame}
          meshVertices={vertices}
          meshColors={meshColors}
          meshEdges={mesh.edges}
          meshVisible={showMesh}
        />
        <aside className="side-panel">
          <Panel title="Characters">
            <CharacterList characters={characters} />
          </Panel>
          <Panel title="View">
            <Toggle label="Interaction mesh" checked={showMesh} onChange={setShowMesh} disabled={!scene} hint={meshHint} />
          </Panel>
          {scene && (
            <Panel title="Clip">
              <dl className="facts">
                <dt>Frames</dt><dd>{frameCount}</dd>
                <dt>Rate</dt><dd>{Math.round(fps * 100) / 100} fps</dd>
                <dt>Length</dt><dd>{(frameCount / fps).toFixed(2)} s</dd>
              </dl>
            </Panel>
          )}
        </aside>
      </main>
      <footer className="transport-bar">
        <Transport
          frame={playback.frame}
          frameCount={frameCount}
          fps={fps}
          playing={playback.playing}
          onToggle={playback.toggle}
          onSeek={playback.seek}
          disabled={!scene}
        />
      </footer>
    </div>
  );
}

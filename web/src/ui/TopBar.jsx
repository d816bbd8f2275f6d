// The header: brand and pitch, opening clips, the scene's title, the document's actions (undo,
// redo, export, re-solve, share), the status line and the About view it opens.
import { OpenClips } from './OpenClips.jsx';
import { Pitch } from './DropHint.jsx';
import { StatusLine } from './StatusLine.jsx';
import { AboutDialog } from './AboutDialog.jsx';
import { memo, useState } from 'react';

function Action({ children, ...props }) {
  return (
    <button type="button" className="small-button" {...props}>
      {children}
    </button>
  );
}

function TopBarView({ onFiles, onDemo, title, storedShown, actions, status, children }) {
  const [about, setAbout] = useState(false);
  const { undo, redo, canUndo, canRedo, exportAs, canExport, resolve, canResolve, share, canShare } = actions;
  return (
    <header className="topbar">
      <h1 className="brand">Duet</h1>
      <Pitch />
      <OpenClips onFiles={onFiles} onDemo={onDemo} />
      <span className="scene-title">{title}</span>
      {storedShown && (
        <span
          className="stored-badge"
          data-testid="stored-result"
          title="The shared positions and measures, as stored; nothing has been solved here yet"
        >
          Shared result, as stored
        </span>
      )}
      <div className="topbar-actions">
        <Action onClick={undo} disabled={!canUndo} title="Ctrl+Z">
          Undo
        </Action>
        <Action onClick={redo} disabled={!canRedo} title="Ctrl+Shift+Z">
          Redo
        </Action>
        <Action onClick={() => exportAs('bvh')} disabled={!canExport}>
          Export BVH
        </Action>
        <Action onClick={() => exportAs('gltf')} disabled={!canExport}>
          Export glTF
        </Action>
        <button
          type="button"
          className="small-button"
          onClick={resolve}
          disabled={!canResolve}
          title="Run the solver again with these settings"
        >
          Re-solve
        </button>
        <button type="button" className="small-button" onClick={share} disabled={!canShare}>
          Share
        </button>
        {children}
      </div>
      <StatusLine {...status} onAbout={() => setAbout(true)} />
      <AboutDialog open={about} onClose={() => setAbout(false)} isolated={status.isolated} solver={status.solver} />
    </header>
  );
}

/** Memoised: the page re-renders on every frame of playback, this only when its props change. */
export const TopBar = memo(TopBarView);

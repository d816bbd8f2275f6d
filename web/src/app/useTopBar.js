// The top bar's actions (undo/redo, export, re-solve, share) and engine status, each one memoised
// object: the page re-renders on every frame of playback, and the top bar must not re-render with it.
import { useMemo } from 'react';
import { useLatestCallback } from './useLatestCallback.js';

export function useTopBar({ editor, exp, share, sr, scene, live, holding, rt, solver, project, layers, vd }) {
  const canExport = !!live && !exp.task;
  const canResolve = !!scene && !!rt.controller && (holding || rt.phase !== 'solving');
  const canShare = !!scene && !share.task;
  const exportAs = useLatestCallback(exp.run);
  const onShare = useLatestCallback(share.onShare);
  const { undo, redo, canUndo, canRedo } = editor;
  const resolve = sr.resolve;
  const actions = useMemo(
    () => ({ undo, redo, canUndo, canRedo, exportAs, canExport, resolve, canResolve, share: onShare, canShare }),
    [undo, redo, canUndo, canRedo, exportAs, canExport, resolve, canResolve, onShare, canShare],
  );
  const meshError = layers.mesh ? vd.mesh.error : null;
  const solveError = rt.scene === scene ? rt.error : null;
  const isolated = typeof window !== 'undefined' && window.crossOriginIsolated === true;
  const status = useMemo(
    () => ({ isolated, solver, sceneError: project.error, meshError, solveError }),
    [isolated, solver, project.error, meshError, solveError],
  );
  return { actions, status };
}

// What the view shows: the layers (overlays, the performers' own characters), naive vs solved
// (compare: 'solved' | 'naive' | 'both'), following the pair, and a token that asks the viewer
// to frame the pair again.
import { useCallback, useState } from 'react';

export const DEFAULT_LAYERS = Object.freeze({
  mesh: false,
  ghost: false,
  capsules: false,
  plants: false,
  balance: false,
  // the performers' own characters (issue #11)
  targets: true,
  naive: false,
  restGhost: true,
  chains: true,
  limbIK: false,
});

export function useViewLayers() {
  const [layers, setLayers] = useState(DEFAULT_LAYERS);
  const [compare, setCompare] = useState('solved');
  const [follow, setFollow] = useState(false);
  const [cameraReset, setCameraReset] = useState(0);
  const setLayer = useCallback((k) => (v) => setLayers((l) => ({ ...l, [k]: v })), []);
  const resetCamera = useCallback(() => setCameraReset((n) => n + 1), []);
  const [frameSelection, setFrameSelection] = useState(0); // F: bumps to frame the selection
  const frameOnSelection = useCallback(() => setFrameSelection((n) => n + 1), []);
  return {
    layers,
    setLayer,
    compare,
    setCompare,
    follow,
    setFollow,
    cameraReset,
    resetCamera,
    frameSelection,
    frameOnSelection,
  };
}

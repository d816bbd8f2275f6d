// React glue for the retarget controller: one controller per solver client; a new scene is
// preprocessed once; every settings change re-solves after a short debounce (slider drags),
// from the playhead. Returns the controller's state (phase, input, live, version).
import { useEffect, useRef, useState } from 'react';
import { createRetargetController } from './retarget-controller.js';

const DEBOUNCE_MS = 120;

export function useRetarget({ solver, scene, settings, playheadRef }) {
  const [state, setState] = useState({ phase: 'idle', input: null, live: null, error: null, sceneId: 0, version: 0 });
  const [controller, setController] = useState(null);
  const sceneReady = useRef(0);

  useEffect(() => {
    if (solver.state !== 'ready' || !solver.client) return undefined;
    const rc = createRetargetController(solver.client, { threads: solver.poolSize ?? solver.threads, onState: setState });
    setController(rc);
    return () => { rc.dispose(); setController(null); };
  }, [solver.client, solver.state, solver.poolSize, solver.threads]);

  useEffect(() => {
    if (!controller || !scene) return;
    controller.setScene(scene).then((info) => { if (info) sceneReady.current += 1; }, () => {});
  }, [controller, scene]);

  const settingsKey = settings ? JSON.stringify(settings) : '';
  useEffect(() => {
    if (!controller || !scene || !settings) return undefined;
    const t = setTimeout(() => controller.solve(settings, playheadRef?.current ?? 0), DEBOUNCE_MS);
    return () => clearTimeout(t);
    // eslint-disable-next-line react-hooks/exhaustive-deps
  }, [controller, scene, settingsKey]);

  return { ...state, controller };
}

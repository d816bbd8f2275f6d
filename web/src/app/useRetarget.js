// React glue for the retarget controller: one controller per solver client; a new scene is
// preprocessed once; every settings change re-solves after a short debounce (slider drags),
// a posture edit's release at once (core/editor/solve-delay.js), from the playhead. Returns the
// controller's state (phase, input, live, version) and resolve() (run the solver again with the
// current settings) and upToDate.
// hold: while true nothing is solved automatically (a shared result is shown as stored; the
// scene is still preprocessed); when it turns false the current settings are solved.
import { useCallback, useEffect, useLayoutEffect, useRef, useState } from 'react';
import { createRetargetController } from './retarget-controller.js';
import { solveThreads } from '../../../core/solver/solve-threads.js';
import { solveDelay } from '../../../core/editor/solve-delay.js';

export function useRetarget({ solver, scene, input, settings, playheadRef, hold = false }) {
  const [state, setState] = useState({ phase: 'idle', input: null, live: null, error: null, sceneId: 0, version: 0 });
  const [controller, setController] = useState(null);
  const sceneReady = useRef(0);
  const [asked, setAsked] = useState(''); // the settings of the last solve asked for
  const [askedInput, setAskedInput] = useState(null); // and its solver input (a mapping edit makes a new one)
  const [solves, setSolves] = useState(0); // solves started on this page (tests read it)

  useEffect(() => {
    if (solver.state !== 'ready' || !solver.client) return undefined;
    const rc = createRetargetController(solver.client, {
      // a core stays with the render loop (core/solver/solve-threads.js)
      threads: solveThreads(solver.poolSize ?? solver.threads, navigator.hardwareConcurrency),
      onState: setState,
    });
    // the controller subscribes to the worker's events: it lives as long as this effect
    // eslint-disable-next-line react-hooks/set-state-in-effect -- an external object made and disposed here
    setController(rc);
    return () => {
      rc.dispose();
      setController(null);
    };
  }, [solver.client, solver.state, solver.poolSize, solver.threads]);

  useEffect(() => {
    if (!controller || !scene) return;
    controller.setScene(scene, input).then(
      (info) => {
        if (info) sceneReady.current += 1;
      },
      () => {},
    );
  }, [controller, scene, input]);

  const settingsKey = settings ? JSON.stringify(settings) : '';
  const settingsRef = useRef(settings); // what resolve() solves, without a new resolve per settings object
  const inputRef = useRef(input);
  const askedRef = useRef(null); // the settings and input of the last solve (what a change is measured from)
  useLayoutEffect(() => {
    settingsRef.current = settings;
    inputRef.current = input;
  }, [settings, input]);
  const resolve = useCallback(() => {
    if (!controller || !settingsRef.current) return;
    controller.solve(settingsRef.current, playheadRef?.current ?? 0);
    askedRef.current = { settings: settingsRef.current, input: inputRef.current };
    setAsked(JSON.stringify(settingsRef.current));
    setAskedInput(inputRef.current);
    setSolves((n) => n + 1);
  }, [controller, playheadRef]);

  // every settings change (by value), and a new input (another target character's bone lengths,
  // a new scene for the solver too), re-solves after the debounce; a posture edit alone at once
  useEffect(() => {
    if (!scene || !settingsKey || hold) return undefined;
    const sameInput = inputRef.current === askedRef.current?.input;
    const delay = sameInput ? solveDelay(askedRef.current?.settings, settingsRef.current) : solveDelay(null, null);
    const t = setTimeout(resolve, delay);
    return () => clearTimeout(t);
  }, [resolve, scene, input, settingsKey, hold]);

  // upToDate: the live result (when done) belongs to the current settings and solver input, not
  // to the ones before a change that is still in its debounce
  const upToDate = !!settingsKey && asked === settingsKey && askedInput === input;
  return { ...state, controller, resolve, solves, upToDate };
}

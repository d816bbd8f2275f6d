// Owns the solver client (one worker holding the WASM module) for the page's lifetime and
// reports its state for the status line.
import { useEffect, useState } from 'react';
import { createSolverClient } from '../solver/solver-client.js';

export function useSolver() {
  const [solver, setSolver] = useState({ client: null, state: 'loading', version: null, threads: null, error: null });

  useEffect(() => {
    let client = null;
    let ready;
    try {
      client = createSolverClient();
      ready = client.ready;
    } catch (e) {
      ready = Promise.reject(e); // reported like a module that cannot load
    }
    let live = true;
    // the state changes when the worker answers (the client is not usable before it is ready)
    ready.then(
      ({ threads, version, poolSize }) => {
        if (live) setSolver({ client, state: 'ready', version, threads, poolSize, error: null });
      },
      (e) => {
        if (live)
          setSolver({ client: null, state: 'error', version: null, threads: null, error: e?.message ?? String(e) });
      },
    );
    return () => {
      live = false;
      client?.dispose();
    };
  }, []);

  return solver;
}

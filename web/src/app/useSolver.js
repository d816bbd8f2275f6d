// Owns the solver client (one worker holding the WASM module) for the page's lifetime and
// reports its state for the status line.
import { useEffect, useState } from 'react';
import { createSolverClient } from '../solver/solver-client.js';

export function useSolver() {
  const [solver, setSolver] = useState({ client: null, state: 'loading', version: null, threads: null, error: null });

  useEffect(() => {
    let client;
    let live = true;
    try {
      client = createSolverClient();
    } catch (e) {
      setSolver({ client: null, state: 'error', version: null, threads: null, error: e?.message ?? String(e) });
      return undefined;
    }
    setSolver({ client, state: 'loading', version: null, threads: null, error: null });
    client.ready.then(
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
      client.dispose();
    };
  }, []);

  return solver;
}

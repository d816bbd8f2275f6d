// A typed consumer of the JS bridge to the engine: compiles only if wasm-module.d.ts,
// wasm-engine.d.ts and the named codes fit how the solve session uses them. Not run: tsc checks it
// (tests/types/tsconfig.json, `npm run typecheck`, in the lint suite).
// SPDX-License-Identifier: GPL-3.0-or-later
import { createWasmSolver, type SolveReport, type WasmSolver } from '../../core/solver/wasm-engine.js';
import { loadDuetModule, type DuetModule } from '../../core/solver/wasm-module.js';
import { STAGE, WINDOW_STATE, runStopped, stageName } from '../../core/solver/engine-codes.js';
import { SETTINGS, defaultSettings } from '../../core/solver/settings-schema.js';
import { settingsText } from '../../core/solver/solver-input.js';

export async function solveOnce(sceneBytes: Uint8Array): Promise<number> {
  const module: DuetModule = await loadDuetModule({ poolSize: 1 });
  const solver: WasmSolver = createWasmSolver(module, sceneBytes);
  const { status, report, positions } = solver.run(settingsText(defaultSettings()));
  const r: SolveReport = report;
  const lv0: number = r.settings['lv0'] as number;
  solver.dispose();
  return status === 'done' && positions ? positions.length + lv0 + SETTINGS.length : -1;
}

export function watch(solver: WasmSolver): string[] {
  const { windows } = solver.start('method=mr\n', 0);
  const seen: string[] = [];
  for (let w = 0; w < windows.length / 2; w++) {
    if (solver.windowState(w) === WINDOW_STATE.solved) seen.push(`window ${w}`);
  }
  const stage: number = solver.stage();
  if (runStopped(stage)) {
    const done = solver.finish();
    seen.push(done.status, stageName(stage), String(done.report?.timing.totalMs ?? 0));
  }
  return stage === STAGE.error ? ['error'] : seen;
}

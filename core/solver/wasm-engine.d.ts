// Types of wasm-engine.js: one preprocessed scene on the engine (wasm/src/api/duet_solver_api.h).
// The codes it returns are named in engine-codes.js; the report's shape is the engine's JSON
// (wasm/src/api/solver_codec.cpp reportJson), typed here in the parts the callers read.
// Checked by `npm run typecheck` (tests/types/tsconfig.json: wasm-engine.js against this file
// and a typed consumer), which the lint suite runs.
// SPDX-License-Identifier: GPL-3.0-or-later
import type { DuetModule } from './wasm-module.js';

export type RunStatusName = 'done' | 'cancelled';

export interface IterationStats {
  iteration: number;
  boneErrorPct: number;
  /** The objective after the iteration, null where not computed (traceEnergy off). */
  energy: number | null;
  ms: number;
  activeCollisions: number;
  activeBalance: number;
  /** Per row of the engine's term table, where the energy was computed. */
  termEnergy?: Record<string, number>;
}

export interface SolveReport {
  method: 'mr' | 'sp';
  solver: 'lg' | 'gn';
  /** Every scalar setting as the engine read it, by settings-schema.js key. */
  settings: Record<string, number | boolean | string>;
  weights: Record<string, number>;
  threads: number;
  cancelled: boolean;
  keyframes: number[];
  windows: [number, number][];
  stats: { sp: IterationStats[]; lv0: IterationStats[]; lv1: IterationStats[][] };
  timing: { preprocessMs: number; keyframesMs: number; lv0Ms: number; lv1Ms: number; spMs: number; totalMs: number };
  /** [vertex, first frame, last frame] per foot plant. */
  plants: [number, number, number][];
  meshEdgesPerFrame: number;
  metrics: Record<string, unknown>;
  naive: Record<string, unknown>;
  [more: string]: unknown;
}

export interface RunResult {
  status: RunStatusName;
  report: SolveReport;
  /** frames * vertices * 3 solved positions (metres), or null. */
  positions: Float64Array | null;
  /** The Lv0 preview (MR), or null. */
  preview: Float64Array | null;
}

export interface StartedRun {
  /** [k0, k1] pairs of the Lv1 windows. */
  windows: Int32Array;
  keyframes: Int32Array;
}

export interface WasmSolver {
  readonly frames: number;
  readonly vertices: number;
  readonly preprocessMs: number;
  /** Synchronous solve with a settings text (settingsText). Throws the engine's message. */
  run(settings: string): RunResult;
  /** Reconstruction error (eq. 4, m^2) of count keyframes. */
  keyframeError(method: 'fd' | 'cs', count: number): number;
  meshEdges(frame: number): Uint32Array;
  /**
   * Asynchronous run (pthread); watch stage(), windowState(w), liveFrames(); finish() once runStopped(stage()).
   * Aborting `signal` (the solve session's token) stops the run and its pthreads within one iteration.
   */
  start(settings: string, playhead?: number, signal?: AbortSignal): StartedRun;
  /** A STAGE code. */
  stage(): number;
  setPlayhead(frame: number): void;
  /** A WINDOW_STATE code. */
  windowState(w: number): number;
  /** Frames [first, last] of the live buffer (metres). */
  liveFrames(first: number, last: number): Float32Array;
  finish(): { status: RunStatusName; report: SolveReport | null };
  dispose(): void;
}

/** Preprocesses the scene buffer (scene-codec.js layout); throws with the engine's message. */
export function createWasmSolver(
  module: DuetModule,
  sceneBytes: Uint8Array,
  options?: { threads?: number },
): WasmSolver;

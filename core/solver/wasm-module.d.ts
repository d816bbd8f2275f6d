// Types of wasm-module.js: the Emscripten module of the engine (its C exports, wasm/src/api/*.h)
// and the helpers around it. Checked by `npm run typecheck` (tests/types/tsconfig.json), which the
// lint suite runs.
// SPDX-License-Identifier: GPL-3.0-or-later

/** A pointer into the module's heap (bytes). 0 is null. */
export type Ptr = number;
/** An opaque solver handle (duet_solver_create). 0 is null. */
export type Handle = number;

/** The engine's C exports as the module exposes them (wasm/src/api/duet_c_api.h, duet_solver_api.h). */
export interface DuetModule {
  HEAPU8: Uint8Array;
  HEAP32: Int32Array;
  HEAPU32: Uint32Array;
  HEAPF64: Float64Array;
  UTF8ToString(ptr: Ptr): string;
  _malloc(bytes: number): Ptr;
  _free(ptr: Ptr): void;
  /** Set by loadDuetModule: the pthread pool size and the engine's version line. */
  duetPoolSize: number;
  duetVersion: string;
  PThread?: { terminateAllThreads(): void };

  _duet_version(): Ptr;
  _duet_threads(): number;
  _duet_interaction_mesh_edges(xyz: Ptr, n: number, edgesOut: Ptr, maxEdges: number): number;
  _duet_support_polygon(xy: Ptr, n: number, outXy: Ptr, maxPoints: number): number;
  _duet_last_error(): Ptr;

  _duet_solver_create(scene: Ptr, length: number, threads: number): Handle;
  _duet_solver_destroy(h: Handle): void;
  _duet_solver_frames(h: Handle): number;
  _duet_solver_vertices(h: Handle): number;
  _duet_solver_preprocess_ms(h: Handle): number;
  /** A RUN_STATUS code, or -1 (duet_last_error). */
  _duet_solver_run(h: Handle, settings: Ptr): number;
  _duet_solver_positions(h: Handle): Ptr;
  _duet_solver_preview(h: Handle): Ptr;
  _duet_solver_report(h: Handle): Ptr;
  _duet_solver_cancel_flag(h: Handle): Ptr;
  /** method: a KEYFRAME_METHOD code. */
  _duet_solver_keyframe_error(h: Handle, method: number, count: number): number;
  _duet_solver_start(h: Handle, settings: Ptr): number;
  /** Points at an int32 STAGE code. */
  _duet_solver_stage(h: Handle): Ptr;
  _duet_solver_playhead(h: Handle): Ptr;
  _duet_solver_live(h: Handle): Ptr;
  /** Points at one int32 WINDOW_STATE code per window. */
  _duet_solver_window_states(h: Handle): Ptr;
  _duet_solver_windows(h: Handle): Ptr;
  _duet_solver_window_count(h: Handle): number;
  _duet_solver_keyframes(h: Handle): Ptr;
  _duet_solver_keyframe_count(h: Handle): number;
  _duet_solver_finish(h: Handle): number;
  _duet_solver_mesh_edges(h: Handle, frame: number, edgesOut: Ptr, maxEdges: number): number;
}

export interface LoadOptions {
  /** pthread workers (default: the machine's cores, clamped). */
  poolSize?: number;
  scriptUrl?: string;
  wasmUrl?: string;
  moduleUrl?: string;
  wasmBinary?: ArrayBuffer | Uint8Array;
  print?: (line: string) => void;
  printErr?: (line: string) => void;
}

export function loadDuetModule(opts?: LoadOptions): Promise<DuetModule>;
/** Interaction-mesh edges of n points (xyz, metres) as index pairs. */
export function interactionMeshEdges(module: DuetModule, positions: Float64Array | ArrayLike<number>): Uint32Array;
/** The convex hull (CCW) of 2D points as x, y pairs. */
export function supportPolygon(module: DuetModule, xy: Float64Array | ArrayLike<number>): Float64Array;
export function duetThreads(module: DuetModule): number;
export function duetVersion(module: DuetModule): string;
export function disposeDuetModule(module: DuetModule): void;

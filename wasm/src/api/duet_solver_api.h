// Duet - the solver's C API (what the WebAssembly module exports for the solver worker and the
// CLI's wasm engine; the native CLI calls the same C++ underneath).
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A handle owns one preprocessed scene (the buffer of api/solver_codec.h) and the result of its
// last run. Runs are synchronous; another thread cancels a run by storing a non-zero int at
// duet_solver_cancel_flag(h) (in WASM: Atomics.store on HEAP32), checked between iterations.
// Errors: create returns null and run returns -1, with the message in duet_last_error().
#pragma once

#include <stdint.h>

#include "api/duet_c_api.h"

#ifdef __cplusplus
extern "C" {
#endif

// threads: workers for the preprocessing's per-frame mesh and Laplacian (WASM: at most the
// module's pthread pool; clamped to 1..the logical cores).
DUET_API void* duet_solver_create(const uint8_t* scene, int length, int threads);
DUET_API void duet_solver_destroy(void* handle);
DUET_API const char* duet_last_error(void);

DUET_API int duet_solver_frames(void* handle);
DUET_API int duet_solver_vertices(void* handle);
DUET_API double duet_solver_preprocess_ms(void* handle);

// The numbers below are named once in core/solver/engine-codes.js (generated engine_codes.h:
// RunStage, WindowState, RunStatus, KeyframeMethodCode; JS: STAGE, WINDOW_STATE, ...).

// Runs with the settings text (key=value lines). A RunStatus (0 done, 1 cancelled), -1: error.
DUET_API int duet_solver_run(void* handle, const char* settings);

// Of the last run: frames*vertices*3 solved positions (metres), the Lv0 preview (MR), the
// report JSON. Valid until the next run or destroy.
DUET_API const double* duet_solver_positions(void* handle);
DUET_API const double* duet_solver_preview(void* handle);
DUET_API const char* duet_solver_report(void* handle);

DUET_API int32_t* duet_solver_cancel_flag(void* handle);

// Reconstruction error (eq. 4, m^2) of `count` keyframes chosen by Frame Decimation (method 0)
// or Curve Simplification (method 1: KeyframeMethodCode) from the scene's reference motion; -1 on bad arguments.
DUET_API double duet_solver_keyframe_error(void* handle, int method, int count);

// Asynchronous runs, for the browser's solver worker: start returns at once (the run goes on
// on a pthread), and the caller watches shared memory: duet_solver_live() (frames*vertices*3:
// the Lv0 preview as soon as Lv0 is done, then each Lv1 window when it is solved; allocated once
// per scene: a frame is this run's once its window's state says so, before that it may hold the
// last run's),
// duet_solver_window_states() (WindowState: 0 pending, 1 solving, 2 solved; duet_solver_window_count()
// windows, whose [k0, k1] pairs are at duet_solver_windows()), duet_solver_stage() (RunStage: 0 idle,
// 1 keyframes, 2 lv0, 3 lv1, 4 done, 5 cancelled, 6 error). Storing a frame in
// duet_solver_playhead() reorders the windows not yet taken. After stage 4/5/6 call
// duet_solver_finish() (joins the thread; then report/positions hold the run's result). The stage
// says 4 or 5 only once the run's report is made and it starts no more threads, so that join
// never waits on a thread the module's main thread has yet to start.
// Returns 0, or -1 (bad settings: duet_last_error()).
DUET_API int duet_solver_start(void* handle, const char* settings);
DUET_API int32_t* duet_solver_stage(void* handle);
DUET_API int32_t* duet_solver_playhead(void* handle);
DUET_API double* duet_solver_live(void* handle);
DUET_API int32_t* duet_solver_window_states(void* handle);
DUET_API int32_t* duet_solver_windows(void* handle);
DUET_API int duet_solver_window_count(void* handle);
DUET_API int32_t* duet_solver_keyframes(void* handle);  // of the started run (MR)
DUET_API int duet_solver_keyframe_count(void* handle);
DUET_API int duet_solver_finish(void* handle);

// The interaction mesh of a frame of the preprocessed scene (scene vertices and ground
// points): as duet_interaction_mesh_edges.
DUET_API int duet_solver_mesh_edges(void* handle, int frame, int* edges_out, int max_edges);

#ifdef __cplusplus
}
#endif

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

DUET_API void* duet_solver_create(const uint8_t* scene, int length);
DUET_API void duet_solver_destroy(void* handle);
DUET_API const char* duet_last_error(void);

DUET_API int duet_solver_frames(void* handle);
DUET_API int duet_solver_vertices(void* handle);
DUET_API double duet_solver_preprocess_ms(void* handle);

// Runs with the settings text (key=value lines). 0: done, 1: cancelled, -1: error.
DUET_API int duet_solver_run(void* handle, const char* settings);

// Of the last run: frames*vertices*3 solved positions (metres), the Lv0 preview (MR), the
// report JSON. Valid until the next run or destroy.
DUET_API const double* duet_solver_positions(void* handle);
DUET_API const double* duet_solver_preview(void* handle);
DUET_API const char* duet_solver_report(void* handle);

DUET_API int32_t* duet_solver_cancel_flag(void* handle);

// The interaction mesh of a frame of the preprocessed scene (scene vertices and ground
// points): as duet_interaction_mesh_edges.
DUET_API int duet_solver_mesh_edges(void* handle, int frame, int* edges_out, int max_edges);

#ifdef __cplusplus
}
#endif

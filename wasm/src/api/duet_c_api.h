// Duet - the C API of the engine: what the WebAssembly module exports (and the native CLI
// links). Plain C types only: pointers into the module's heap and lengths.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Thin on purpose: the solver entry points (duet_solver_*) live next to this file, in their
// own translation units. No function here throws; errors are reported by return codes.
#pragma once

#ifdef __EMSCRIPTEN__
#include <emscripten/emscripten.h>
#define DUET_API EMSCRIPTEN_KEEPALIVE
#else
#define DUET_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

// Interaction mesh edges (Delaunay tetrahedralization, see wasm/src/mesh/interaction_mesh.h)
// of the n points xyz[0..3n). Writes the edges as pairs edges_out[2k], edges_out[2k+1]
// (i < j, sorted, unique) and returns the edge count E, when E <= max_edges.
// Returns -E (the needed max_edges, as a negative number) when E > max_edges: nothing useful
// is written then; call again with a buffer of 2*E ints. (E is at most about 7n for mocap
// skeletons; n*(n-1)/2 in the worst case.) An empty mesh returns 0.
// Returns -1 on invalid input (n < 0, null pointers with n > 0, non-finite coordinates,
// max_edges < 0) or internal failure. Note -1 is never a "needed" answer since a 1-edge mesh
// always fits when max_edges >= 1; callers must pass max_edges >= 1.
DUET_API int duet_interaction_mesh_edges(const double* xyz, int n, int* edges_out, int max_edges);

// Support polygon (convex hull, CCW) of n 2D points xy[0..2n); writes up to max_points
// points (x, y) into out_xy and returns the hull size h (h > max_points: only max_points are
// written; h <= n always). -1 on invalid input. See wasm/src/geometry/support_polygon.h.
DUET_API int duet_support_polygon(const double* xy, int n, double* out_xy, int max_points);

// Hardware threads the module sees: std::thread::hardware_concurrency() natively;
// navigator.hardwareConcurrency (browser) or os.cpus().length (Node) in WebAssembly.
// In WASM, do not run more pthreads at once than the pthread pool size (Module.duetPoolSize,
// see web/src/solver/wasm-module.js): a thread beyond the pool needs the event loop.
DUET_API int duet_threads(void);

// "duet-engine <version> (<native|wasm>, <pthreads|no threads>, CGAL x.y, Eigen x.y.z, spade)"
// Static string, never freed.
DUET_API const char* duet_version(void);

#ifdef __cplusplus
}
#endif

// Duet - C API. See duet_c_api.h.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "api/duet_c_api.h"

#include <CGAL/version.h>
#include <Eigen/Core>

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "geometry/support_polygon.h"
#include "mesh/interaction_mesh.h"

#ifdef __EMSCRIPTEN__
#include <emscripten/threading.h>
#endif

#ifndef DUET_ENGINE_VERSION
#define DUET_ENGINE_VERSION "0.1.0"
#endif

#define DUET_STR2(x) #x
#define DUET_STR(x) DUET_STR2(x)

extern "C" {

int duet_interaction_mesh_edges(const double* xyz, int n, int* edges_out, int max_edges) {
  if (n < 0 || max_edges < 0 || (n > 0 && xyz == nullptr)) return -1;
  try {
    const auto edges = duet::interactionMeshEdges(xyz, n);
    const int e = static_cast<int>(edges.size());
    if (e > max_edges) return -e;
    if (e > 0 && edges_out == nullptr) return -1;
    for (int k = 0; k < e; ++k) {
      edges_out[2 * k] = edges[k].first;
      edges_out[2 * k + 1] = edges[k].second;
    }
    return e;
  } catch (...) {
    return -1;
  }
}

int duet_support_polygon(const double* xy, int n, double* out_xy, int max_points) {
  if (n < 0 || max_points < 0 || (n > 0 && xy == nullptr)) return -1;
  try {
    std::vector<Eigen::Vector2d> pts(n);
    for (int i = 0; i < n; ++i) pts[i] = Eigen::Vector2d(xy[2 * i], xy[2 * i + 1]);
    const auto poly = duet::supportPolygon(pts);
    const int h = static_cast<int>(poly.size());
    if (out_xy != nullptr) {
      for (int k = 0; k < h && k < max_points; ++k) {
        out_xy[2 * k] = poly[k].x();
        out_xy[2 * k + 1] = poly[k].y();
      }
    }
    return h;
  } catch (...) {
    return -1;
  }
}

int duet_threads(void) {
#ifdef __EMSCRIPTEN__
  int n = emscripten_num_logical_cores();
#else
  int n = static_cast<int>(std::thread::hardware_concurrency());
#endif
  return n > 0 ? n : 1;
}

const char* duet_version(void) {
  static const std::string v = std::string("duet-engine ") + DUET_ENGINE_VERSION +
#ifdef __EMSCRIPTEN__
                               " (wasm"
#else
                               " (native"
#endif
#if defined(__EMSCRIPTEN_PTHREADS__) || (!defined(__EMSCRIPTEN__))
                               ", pthreads"
#else
                               ", no threads"
#endif
                               ", CGAL " CGAL_STR(CGAL_VERSION) ", Eigen " DUET_STR(EIGEN_WORLD_VERSION) "." DUET_STR(
                                   EIGEN_MAJOR_VERSION) "." DUET_STR(EIGEN_MINOR_VERSION) ", " +
                               std::string(duet_spade_version()) + ")";
  return v.c_str();
}

}  // extern "C"

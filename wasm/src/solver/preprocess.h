// Duet solver - per-scene preprocessing, done once and reused by every solve of the scene:
// ground points, the interaction mesh and its Laplacian coordinates per frame, reference bone
// lengths, planted-foot phases, capsule pairs that may collide, and segment mass weights.
// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <utility>
#include <vector>

#include "solver/frame_meshes.h"
#include "solver/laplacian.h"
#include "solver/types.h"

namespace duet {

struct Preprocessed {
  int frames = 0;
  int vertices = 0;            // scene vertices
  int groundCount = 0;         // fixed points on the floor, appended after the scene vertices
  int meshVertices = 0;        // vertices + groundCount
  std::vector<double> ground;  // frames * groundCount * 3 (groundGrid)
  const double* groundAt(int f) const { return ground.data() + size_t(f) * groundCount * 3; }
  // per frame, over mesh vertices: its Laplacian operator is frameLaplacian's (made when needed)
  FrameMeshes meshes;
  std::vector<double> boneLength;  // per bone, mean over the reference frames
  // Per-bone weight factor (mean length / length)^2, at least 0.3: the bone residual becomes
  // relative, as the bone-length error (eq. 5) is, so a 3 cm finger bone is held as firmly as a
  // 40 cm femur; the floor keeps long bones from going slack (measured, BENCHMARKS.md).
  std::vector<double> boneWeight;
  std::vector<std::vector<std::pair<int, int>>> plants;          // per vertex, inclusive frame ranges
  std::vector<std::pair<int, int>> capsulePairs;                 // bone pairs checked for collision
  std::vector<std::vector<std::pair<int, double>>> massWeights;  // per character: (vertex, weight), sum 1
  // weight: (1 - d / contactRadius)^2, divided by the larger of its two vertices' sums of those
  // (when over 1), so a vertex in a tight embrace with many close partners is not held harder
  // than one with a single touch
  struct Contact {
    int a, b;
    double distance;
    double weight;
  };
  // per frame: vertex pairs of different characters closer than contactRadius
  std::vector<std::vector<Contact>> contacts;
  double contactRadius = 0.25;
  double milliseconds = 0;
};

// Frame f's ground points: a 3 x 3 grid on the floor over the area the characters' roots cover
// within kGroundWindowSeconds of f, 0.5 m beyond it (frames * kGroundPoints * 3 values, metres). A take no
// longer than the window has one grid, over all of it; a longer one a grid that follows the
// characters, so that a part of a long take is anchored as the same motion alone would be (over
// the whole of a 10-minute take that walks 96 m the grid's points stood 48 m apart).
constexpr double kGroundWindowSeconds = 10.0;
constexpr int kGroundPoints = 9;  // a frame's 3 x 3 grid
std::vector<double> groundGrid(const SceneInput& scene);

// positions of mesh vertices in frame f: the scene's, then the ground points.
void meshPositions(const SceneInput& scene, const Preprocessed& pre, int f, double* out);

// Frame f's Laplacian operator over the mesh vertices, its weights from the reference positions
// (frame_meshes.h says why it is made on demand, not kept per frame).
LaplacianOperator frameLaplacian(const SceneInput& scene, const Preprocessed& pre, int f);

// threads: workers for the per-frame mesh and Laplacian (frames are independent; the result
// does not depend on the count). At most the pthreads the caller may start (WASM: the pool).
Preprocessed preprocess(const SceneInput& scene, bool groundPoints, const ProgressFn& progress = nullptr,
                        bool relativeBoneWeights = true, int threads = 1);

// Throws std::invalid_argument with a clear message when the arrays do not fit together.
void validateScene(const SceneInput& scene);

}  // namespace duet

// Tests of the flat mesh arena (solver/frame_meshes.h) and the Laplacian made from it: the same
// edges back per frame, and the same weights, bit for bit, as from the mesh's own edge list, and as
// each row's inverse distances worked out one row entry at a time (what the per-frame operators
// kept before, issue #14).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "mesh/interaction_mesh.h"
#include "solver/frame_meshes.h"
#include "solver/laplacian.h"

using namespace duet;

namespace {

std::vector<double> randomPoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<double> xyz(size_t(n) * 3);
  for (double& v : xyz) v = U(rng);
  return xyz;
}

std::vector<uint16_t> ends(const std::vector<std::pair<int, int>>& edges) {
  std::vector<uint16_t> e;
  for (auto [a, b] : edges) {
    e.push_back(uint16_t(a));
    e.push_back(uint16_t(b));
  }
  return e;
}

}  // namespace

TEST(FrameMeshes, GivesEachFrameItsEdgesBack) {
  std::vector<std::vector<std::pair<int, int>>> meshes;
  std::vector<std::vector<uint16_t>> perFrame;
  for (unsigned f = 0; f < 5; f++) {
    meshes.push_back(interactionMeshEdges(randomPoints(20 + int(f), f).data(), 20 + int(f)));
    perFrame.push_back(ends(meshes.back()));
  }
  perFrame[2].clear();  // a frame without edges
  meshes[2].clear();
  const FrameMeshes arena(perFrame);
  ASSERT_EQ(arena.frames(), 5);
  for (int f = 0; f < 5; f++) {
    EXPECT_TRUE(perFrame[size_t(f)].empty());  // moved into the arena
    EXPECT_EQ(arena.edgeCount(f), int(meshes[size_t(f)].size()));
    EXPECT_EQ(arena.edges(f), meshes[size_t(f)]);
  }
}

TEST(FrameMeshes, LaplacianFromTheArenaIsBitIdentical) {
  const int n = 40;
  const std::vector<double> xyz = randomPoints(n, 11);
  const auto edges = interactionMeshEdges(xyz.data(), n);
  const std::vector<uint16_t> e = ends(edges);
  const LaplacianOperator a = laplacianOperator(xyz.data(), n, edges);
  const LaplacianOperator b = laplacianOperator(xyz.data(), n, e.data(), int(edges.size()));
  EXPECT_EQ(a.start, b.start);
  EXPECT_EQ(a.neighbour, b.neighbour);
  EXPECT_EQ(a.weight, b.weight);  // exact, not near
  // each row entry's own inverse distance, normalised over its row (the former per-entry formula)
  for (int j = 0; j < n; j++) {
    std::vector<double> w;
    double sum = 0;
    for (int k = a.start[j]; k < a.start[j + 1]; k++) {
      const int q = a.neighbour[k];
      const double d = std::sqrt((xyz[3 * j] - xyz[3 * q]) * (xyz[3 * j] - xyz[3 * q]) +
                                 (xyz[3 * j + 1] - xyz[3 * q + 1]) * (xyz[3 * j + 1] - xyz[3 * q + 1]) +
                                 (xyz[3 * j + 2] - xyz[3 * q + 2]) * (xyz[3 * j + 2] - xyz[3 * q + 2]));
      w.push_back(1.0 / std::max(d, 1e-6));
      sum += w.back();
    }
    for (int k = a.start[j]; k < a.start[j + 1]; k++) EXPECT_EQ(a.weight[size_t(k)], w[size_t(k - a.start[j])] / sum);
  }
}

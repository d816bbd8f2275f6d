// The interaction mesh against CGAL's own Delaunay_triangulation_3 (EPICK, its default predicates,
// the points inserted in input order): interaction_mesh.cpp inserts a large tetrahedron first,
// answers the coplanar orientation's exact zeros itself (for speed in WASM), and so the in-circle
// and in-sphere tests of axis-aligned rectangles' corners (exactly cocircular) and the orientations
// of three points on an axis-parallel line (a grid row) and a fourth; none may change an edge.
// Inputs full of the degeneracies those paths meet: a floor grid at one height under bodies,
// collinear chains, a cube lattice (cospherical everywhere: CGAL's symbolic perturbation).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "mesh/interaction_mesh.h"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Delaunay = CGAL::Delaunay_triangulation_3<
    K, CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_with_info_3<int, K>>>;
using Edges = std::vector<std::pair<int, int>>;

// Distinct points only (the mesh's duplicate handling is tested in interaction_mesh_test.cpp).
Edges cgalEdges(const std::vector<double>& p) {
  Delaunay dt;
  for (int i = 0; i < int(p.size() / 3); ++i) dt.insert(K::Point_3(p[3 * i], p[3 * i + 1], p[3 * i + 2]))->info() = i;
  Edges e;
  for (auto it = dt.finite_edges_begin(); it != dt.finite_edges_end(); ++it) {
    const int a = it->first->vertex(it->second)->info(), b = it->first->vertex(it->third)->info();
    e.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(e.begin(), e.end());
  return e;
}

Edges meshEdges(const std::vector<double>& p) { return duet::interactionMeshEdges(p.data(), int(p.size() / 3)); }

// Bodies (random joints, some in exactly collinear chains) over a 3 x 3 floor grid at y = floor.
std::vector<double> bodiesOverFloor(unsigned seed, double floor) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> p;
  for (int i = 0; i < 40; ++i) p.insert(p.end(), {u(rng), floor + 0.1 + 1.6 * (u(rng) + 1) / 2, u(rng)});
  for (int i = 0; i < 5; ++i) p.insert(p.end(), {0.3, floor + 0.2 + 0.3 * i, -0.2});  // a vertical spine
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) p.insert(p.end(), {-1.5 + 1.5 * i, floor, -1.5 + 1.5 * k});
  return p;
}

TEST(InteractionMeshCgal, SameEdgesAsCgalOverAFloorGrid) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    for (double floor : {0.0, -0.93, 1.0 / 3.0}) {
      const auto p = bodiesOverFloor(seed, floor);
      EXPECT_EQ(meshEdges(p), cgalEdges(p)) << "seed " << seed << ", floor " << floor;
    }
  }
}

TEST(InteractionMeshCgal, SameEdgesAsCgalOnALattice) {
  std::vector<double> p;
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < 3; ++z) p.insert(p.end(), {0.5 * x, 0.25 * y - 1, 0.75 * z});
  EXPECT_EQ(meshEdges(p), cgalEdges(p));
  std::vector<double> plane;  // coplanar in every projection's sense: a 2D grid in y = 2
  for (int x = 0; x < 4; ++x)
    for (int z = 0; z < 4; ++z) plane.insert(plane.end(), {0.1 * x, 2.0, 0.3 * z});
  EXPECT_EQ(meshEdges(plane), cgalEdges(plane));
}

// Rectangles in planes normal to each axis (grids with unequal spacings), next to near-rectangles (one
// corner moved by an ulp: not cocircular, which the rectangle test must not claim) and an isosceles
// trapezoid (cocircular, not a rectangle: left to CGAL), among random points.
TEST(InteractionMeshCgal, SameEdgesAsCgalAroundRectanglesInEveryAxisPlane) {
  for (unsigned seed = 1; seed <= 4; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> p;
    for (int i = 0; i < 25; ++i) p.insert(p.end(), {u(rng), u(rng), u(rng)});
    for (int axis = 0; axis < 3; ++axis) {
      const double at = axis == 1 ? -1.2 : 1.2;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) {
          double q[3];
          q[axis] = at;
          q[(axis + 1) % 3] = -0.9 + 0.7 * i;
          q[(axis + 2) % 3] = -0.8 + 0.45 * k;
          if (seed % 2 == 0 && i == 2 && k == 2) q[(axis + 1) % 3] = std::nextafter(q[(axis + 1) % 3], 9.0);
          p.insert(p.end(), q, q + 3);
        }
    }
    for (double z : {-0.5, 0.5}) p.insert(p.end(), {-0.3 - 0.2 * z, 1.5, z});  // a trapezoid at y = 1.5
    for (double z : {-0.5, 0.5}) p.insert(p.end(), {0.3 + 0.2 * z, 1.5, z});
    EXPECT_EQ(meshEdges(p), cgalEdges(p)) << "seed " << seed;
  }
}

// More points than the edge matrix takes (interaction_mesh.cpp sorts their edges instead): bodies over
// a floor grid, and the same with duplicates, each tied to its representative only.
TEST(InteractionMeshCgal, SameEdgesAsCgalBeyondTheMatrixSize) {
  std::vector<double> p = bodiesOverFloor(1, 0.0);  // its spine and grid once, the other seeds' bodies
  for (unsigned seed = 2; seed <= 15; ++seed) {
    const auto more = bodiesOverFloor(seed, 0.0);
    p.insert(p.end(), more.begin(), more.begin() + 3 * 40);
  }
  ASSERT_GT(p.size() / 3, 600u);
  const Edges distinct = cgalEdges(p);
  EXPECT_EQ(meshEdges(p), distinct);
  const int n = int(p.size() / 3);
  Edges withDuplicates = distinct;
  for (int i : {0, 5, n - 1}) {
    p.insert(p.end(), p.begin() + 3 * i, p.begin() + 3 * i + 3);
    withDuplicates.emplace_back(i, int(p.size() / 3) - 1);
  }
  std::sort(withDuplicates.begin(), withDuplicates.end());
  EXPECT_EQ(meshEdges(p), withDuplicates);
}

}  // namespace

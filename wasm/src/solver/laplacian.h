// Duet solver - Laplacian coordinates of an interaction mesh.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// For mesh vertex j with neighbours N_j (mesh edges):
//   L(p_j) = p_j - sum_{k in N_j} w_jk p_k,   w_jk = (1/|p_j - p_k|) / sum_k (1/|p_j - p_k|)
// so closer neighbours matter more (Ho, Komura and Tai 2010). The weights come from the
// reference frame and stay fixed while the solver moves the vertices.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace duet {

// One frame's Laplacian operator in compressed rows: row j holds (k, w_jk) for k in N_j.
struct LaplacianOperator {
  int n = 0;
  std::vector<int> start;  // n + 1
  std::vector<int> neighbour;
  std::vector<double> weight;  // sums to 1 over each row
};

// Weights from positions xyz (n points) and undirected edges.
LaplacianOperator laplacianOperator(const double* xyz, int n, const std::vector<std::pair<int, int>>& edges);
// The same from edges as uint16 ends a0 b0 a1 b1 ... (solver/frame_meshes.h): the same weights.
LaplacianOperator laplacianOperator(const double* xyz, int n, const uint16_t* ends, int edgeCount);

// delta_j = L(p_j) for every row, as 3n values.
std::vector<double> laplacianCoordinates(const LaplacianOperator& L, const double* xyz);

// sum_j |L(p_j) - delta_j|^2 (metres^2).
double laplacianEnergy(const LaplacianOperator& L, const double* xyz, const double* delta);

}  // namespace duet

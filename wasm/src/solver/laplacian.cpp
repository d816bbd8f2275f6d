// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/laplacian.h"

#include <algorithm>
#include <cmath>

namespace duet {

namespace {

// edge(i) -> (a, b). Each edge's inverse length is worked out once for both of its rows: the
// squared differences of (a, b) and (b, a) are the same doubles, so the weights are those of
// one length per row entry.
template <class Edge>
LaplacianOperator build(const double* xyz, int n, int edgeCount, Edge edge) {
  LaplacianOperator L;
  L.n = n;
  L.start.assign(n + 1, 0);
  for (int i = 0; i < edgeCount; i++) {
    const auto [a, b] = edge(i);
    L.start[a + 1]++;
    L.start[b + 1]++;
  }
  for (int j = 0; j < n; j++) L.start[j + 1] += L.start[j];
  L.neighbour.assign(L.start[n], 0);
  L.weight.assign(L.start[n], 0.0);
  std::vector<int> fill(L.start.begin(), L.start.end() - 1);
  for (int i = 0; i < edgeCount; i++) {
    const auto [a, b] = edge(i);
    const double d = std::sqrt((xyz[3 * a] - xyz[3 * b]) * (xyz[3 * a] - xyz[3 * b]) +
                               (xyz[3 * a + 1] - xyz[3 * b + 1]) * (xyz[3 * a + 1] - xyz[3 * b + 1]) +
                               (xyz[3 * a + 2] - xyz[3 * b + 2]) * (xyz[3 * a + 2] - xyz[3 * b + 2]));
    const double inverse = 1.0 / std::max(d, 1e-6);
    L.weight[fill[a]] = inverse;
    L.neighbour[fill[a]++] = b;
    L.weight[fill[b]] = inverse;
    L.neighbour[fill[b]++] = a;
  }
  for (int j = 0; j < n; j++) {
    double sum = 0;
    for (int e = L.start[j]; e < L.start[j + 1]; e++) sum += L.weight[e];
    for (int e = L.start[j]; e < L.start[j + 1]; e++) L.weight[e] /= sum;
  }
  return L;
}

}  // namespace

LaplacianOperator laplacianOperator(const double* xyz, int n, const std::vector<std::pair<int, int>>& edges) {
  return build(xyz, n, int(edges.size()), [&](int i) { return edges[size_t(i)]; });
}

LaplacianOperator laplacianOperator(const double* xyz, int n, const uint16_t* ends, int edgeCount) {
  return build(xyz, n, edgeCount, [&](int i) { return std::pair<int, int>(ends[2 * i], ends[2 * i + 1]); });
}

std::vector<double> laplacianCoordinates(const LaplacianOperator& L, const double* xyz) {
  std::vector<double> delta(3 * L.n);
  for (int j = 0; j < L.n; j++) {
    for (int c = 0; c < 3; c++) {
      double v = xyz[3 * j + c];
      for (int e = L.start[j]; e < L.start[j + 1]; e++) v -= L.weight[e] * xyz[3 * L.neighbour[e] + c];
      delta[3 * j + c] = v;
    }
  }
  return delta;
}

double laplacianEnergy(const LaplacianOperator& L, const double* xyz, const double* delta) {
  const std::vector<double> d = laplacianCoordinates(L, xyz);
  double e = 0;
  for (size_t i = 0; i < d.size(); i++) e += (d[i] - delta[i]) * (d[i] - delta[i]);
  return e;
}

}  // namespace duet

// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/laplacian.h"

#include <cmath>

namespace duet {

LaplacianOperator laplacianOperator(const double* xyz, int n, const std::vector<std::pair<int, int>>& edges) {
  LaplacianOperator L;
  L.n = n;
  std::vector<int> degree(n, 0);
  for (auto [a, b] : edges) {
    degree[a]++;
    degree[b]++;
  }
  L.start.assign(n + 1, 0);
  for (int j = 0; j < n; j++) L.start[j + 1] = L.start[j] + degree[j];
  L.neighbour.assign(L.start[n], 0);
  L.weight.assign(L.start[n], 0.0);
  std::vector<int> fill(L.start.begin(), L.start.end() - 1);
  for (auto [a, b] : edges) {
    L.neighbour[fill[a]++] = b;
    L.neighbour[fill[b]++] = a;
  }
  for (int j = 0; j < n; j++) {
    double sum = 0;
    for (int e = L.start[j]; e < L.start[j + 1]; e++) {
      const int k = L.neighbour[e];
      const double d = std::sqrt((xyz[3 * j] - xyz[3 * k]) * (xyz[3 * j] - xyz[3 * k]) +
                                 (xyz[3 * j + 1] - xyz[3 * k + 1]) * (xyz[3 * j + 1] - xyz[3 * k + 1]) +
                                 (xyz[3 * j + 2] - xyz[3 * k + 2]) * (xyz[3 * j + 2] - xyz[3 * k + 2]));
      L.weight[e] = 1.0 / std::max(d, 1e-6);
      sum += L.weight[e];
    }
    for (int e = L.start[j]; e < L.start[j + 1]; e++) L.weight[e] /= sum;
  }
  return L;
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

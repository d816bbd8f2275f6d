// Tests of the solver's building blocks: Laplacian, capsules, keyframes, block Cholesky,
// Anderson acceleration.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "solver/anderson.h"
#include "solver/block_banded.h"
#include "solver/capsules.h"
#include "solver/keyframes.h"
#include "solver/laplacian.h"

using namespace duet;

TEST(Laplacian, WeightsSumToOneAndFavourCloseNeighbours) {
  const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 4};
  const LaplacianOperator L = laplacianOperator(xyz, 4, {{0, 1}, {0, 2}, {0, 3}, {1, 2}});
  double sum = 0;
  for (int e = L.start[0]; e < L.start[1]; e++) sum += L.weight[e];
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // 1/1 : 1/2 : 1/4 normalised
  EXPECT_NEAR(L.weight[L.start[0]], (1.0) / (1.75), 1e-12);
  const auto d = laplacianCoordinates(L, xyz);
  EXPECT_NEAR(laplacianEnergy(L, xyz, d.data()), 0.0, 1e-20);
}

TEST(Laplacian, CoordinatesIgnoreTranslation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<double> a(30), b(30);
  for (double& v : a) v = U(rng);
  for (int i = 0; i < 10; i++)
    for (int c = 0; c < 3; c++) b[3 * i + c] = a[3 * i + c] + (c + 1) * 0.7;
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < 10; i++)
    for (int j = i + 1; j < 10; j += 3) edges.emplace_back(i, j);
  const auto L = laplacianOperator(a.data(), 10, edges);
  const auto da = laplacianCoordinates(L, a.data()), db = laplacianCoordinates(L, b.data());
  for (size_t k = 0; k < da.size(); k++) EXPECT_NEAR(da[k], db[k], 1e-12);
}

TEST(Capsules, ClosestPointsOfCrossingAndParallelSegments) {
  auto r = closestSegmentPoints({0, 0, 0}, {2, 0, 0}, {1, -1, 1}, {1, 1, 1});
  EXPECT_NEAR(r.u, 0.5, 1e-12);
  EXPECT_NEAR(r.v, 0.5, 1e-12);
  EXPECT_NEAR(r.distance, 1.0, 1e-12);
  r = closestSegmentPoints({0, 0, 0}, {1, 0, 0}, {3, 0.5, 0}, {4, 0.5, 0});
  EXPECT_NEAR(r.u, 1.0, 1e-12);
  EXPECT_NEAR(r.v, 0.0, 1e-12);
  EXPECT_NEAR(r.distance, std::hypot(2.0, 0.5), 1e-12);
  // brute force check on random segments
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int n = 0; n < 200; n++) {
    Eigen::Vector3d a(U(rng), U(rng), U(rng)), b(U(rng), U(rng), U(rng)), c(U(rng), U(rng), U(rng)),
        d(U(rng), U(rng), U(rng));
    const auto q = closestSegmentPoints(a, b, c, d);
    double best = 1e9;
    for (int i = 0; i <= 200; i++)
      for (int j = 0; j <= 200; j++)
        best = std::min(best, ((a + (b - a) * (i / 200.0)) - (c + (d - c) * (j / 200.0))).norm());
    EXPECT_LE(q.distance, best + 1e-12);
    EXPECT_GE(q.distance, best - 0.02);
  }
}

TEST(Keyframes, KeepEndsRespectGapAndMatchBruteForceDecimation) {
  const int F = 120, V = 3;
  std::vector<double> p(F * V * 3);
  for (int f = 0; f < F; f++)
    for (int v = 0; v < V; v++)
      for (int c = 0; c < 3; c++)
        p[(f * V + v) * 3 + c] = std::sin(0.05 * f * (v + 1) + c) + (f > 60 ? 0.02 * (f - 60) : 0);
  for (int count : {12, 20, 40}) {
    const auto fd = frameDecimation(p.data(), F, V, count, 12);
    const auto cs = curveSimplification(p.data(), F, V, count, 12);
    for (const auto* k : {&fd, &cs}) {
      EXPECT_EQ(k->front(), 0);
      EXPECT_EQ(k->back(), F - 1);
      for (size_t i = 1; i < k->size(); i++) EXPECT_LE((*k)[i] - (*k)[i - 1], 12);
    }
    EXPECT_GE(int(fd.size()), count);  // greedy removal may stop early under the gap bound
    EXPECT_GE(int(cs.size()), count);
    EXPECT_EQ(int(frameDecimation(p.data(), F, V, count, F).size()), count);
  }
  // the heap with local updates removes frames in the same order as a brute-force rescan
  {
    const int G = 40;
    std::vector<int> keys;
    for (int f = 0; f < G; f++) keys.push_back(f);
    while (int(keys.size()) > 9) {
      double best = 1e300;
      size_t bi = 0;
      for (size_t i = 1; i + 1 < keys.size(); i++) {
        if (keys[i + 1] - keys[i - 1] > 12) continue;
        std::vector<int> without = keys;
        without.erase(without.begin() + i);
        const double c = reconstructionError(p.data(), G, V, without);
        if (c < best - 1e-15) {
          best = c;
          bi = i;
        }
      }
      keys.erase(keys.begin() + bi);
    }
    EXPECT_EQ(frameDecimation(p.data(), G, V, 9, 12), keys);
  }
  // only the gap bound: the fewest keyframes that keep every gap within 8
  const auto g = frameDecimation(p.data(), F, V, 0, 8);
  for (size_t i = 1; i < g.size(); i++) EXPECT_LE(g[i] - g[i - 1], 8);
  EXPECT_LE(int(g.size()), 2 * (F - 1) / 8 + 2);
}

TEST(BlockBanded, CholeskySolvesAPentadiagonalBlockSystem) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  const std::vector<int> sizes = {3, 4, 2, 5, 3, 4};
  BlockBandedMatrix A;
  A.resize(sizes);
  int n = 0;
  std::vector<int> off;
  for (int s : sizes) {
    off.push_back(n);
    n += s;
  }
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n, n);
  // random banded B, A = B B^T + I is SPD with bandwidth two blocks only if B is block-lower-bidiagonal... build
  // directly:
  Eigen::MatrixXd Dense = Eigen::MatrixXd::Zero(n, n);
  for (int t = 0; t < 6; t++) {
    for (int u = t; u < std::min(6, t + 3); u++) {
      Eigen::MatrixXd blk = Eigen::MatrixXd::NullaryExpr(sizes[t], sizes[u], [&]() { return U(rng); });
      Dense.block(off[t], off[u], sizes[t], sizes[u]) += blk;
      if (u != t) Dense.block(off[u], off[t], sizes[u], sizes[t]) += blk.transpose();
    }
  }
  Dense = (Dense + Dense.transpose()).eval() * 0.5;
  Dense.diagonal().array() += 12.0;  // diagonally dominant
  for (int t = 0; t < 6; t++) {
    A.diag[t] = Dense.block(off[t], off[t], sizes[t], sizes[t]);
    if (t + 1 < 6) A.up1[t] = Dense.block(off[t], off[t + 1], sizes[t], sizes[t + 1]);
    if (t + 2 < 6) A.up2[t] = Dense.block(off[t], off[t + 2], sizes[t], sizes[t + 2]);
  }
  Eigen::MatrixXd b = Eigen::MatrixXd::NullaryExpr(n, 3, [&]() { return U(rng); });
  std::vector<Eigen::MatrixXd> rhs;
  for (int t = 0; t < 6; t++) rhs.push_back(b.block(off[t], 0, sizes[t], 3));
  BlockBandedCholesky chol;
  ASSERT_TRUE(chol.factorize(A));
  chol.solveInPlace(rhs);
  const Eigen::MatrixXd x = Dense.ldlt().solve(b);
  for (int t = 0; t < 6; t++) EXPECT_LT((rhs[t] - x.block(off[t], 0, sizes[t], 3)).norm(), 1e-10);
  std::vector<Eigen::MatrixXd> y;
  A.multiply(rhs, y);
  for (int t = 0; t < 6; t++) EXPECT_LT((y[t] - b.block(off[t], 0, sizes[t], 3)).norm(), 1e-10);
  (void)R;
}

// On a linear contraction x <- T x + c of dimension d, Anderson with a history of d reaches the
// fixed point after about d + 1 steps (it is then GMRES); the plain iteration is still far off.
TEST(Anderson, SolvesALinearFixedPointInAboutItsDimension) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  const int d = 4;
  Eigen::MatrixXd Q = Eigen::MatrixXd::NullaryExpr(d, d, [&]() { return U(rng); });
  Q = Eigen::HouseholderQR<Eigen::MatrixXd>(Q).householderQ();
  const Eigen::VectorXd eig = (Eigen::VectorXd(d) << 0.95, 0.9, 0.5, -0.3).finished();
  const Eigen::MatrixXd T = Q * eig.asDiagonal() * Q.transpose();
  const Eigen::VectorXd c = Eigen::VectorXd::NullaryExpr(d, [&]() { return U(rng); });
  const Eigen::VectorXd fixed = (Eigen::MatrixXd::Identity(d, d) - T).lu().solve(c);
  AndersonAcceleration aa(d);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(d), plain = x;
  for (int k = 0; k < d + 2; k++) {
    x = aa.next(x, T * x + c);
    plain = T * plain + c;
  }
  EXPECT_LT((x - fixed).norm(), 1e-8 * fixed.norm());
  EXPECT_GT((plain - fixed).norm(), 0.3 * fixed.norm());
  aa.reset();
  const Eigen::VectorXd g = T * x + c;
  EXPECT_EQ(aa.next(x, g), g) << "after a reset the first step is the plain one";
}

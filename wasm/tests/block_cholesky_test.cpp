// Tests of the block-banded Cholesky's structured path (an acceleration-shaped band two blocks
// out) and of the triangular kernels it runs on.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "solver/block_banded.h"
#include "solver/lower_triangular.h"

using namespace duet;

namespace {
Eigen::MatrixXd randomCholeskyFactor(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(n, n, [&]() { return U(rng); });
  A = (A * A.transpose()).eval();
  A.diagonal().array() += 0.5 * n;
  return A.llt().matrixL();
}
}  // namespace

// Sizes on both sides of the direct case and odd halves, so every recursion shape runs.
TEST(LowerTriangular, InverseAndGramianMatchTheDenseOnes) {
  std::mt19937 rng(17);
  for (int n : {1, 2, 7, 31, 32, 33, 50, 67, 130}) {
    const Eigen::MatrixXd L = randomCholeskyFactor(n, rng);
    Eigen::MatrixXd M = Eigen::MatrixXd::Constant(n, n, 7.0);  // the upper part must be cleared
    Eigen::MatrixXd scratch;
    lowerTriangularInverse(L, M, scratch);
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    EXPECT_LT((L * M - I).norm(), 1e-12 * n) << n;
    EXPECT_EQ(M.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().norm(), 0.0) << n;
    Eigen::MatrixXd G = Eigen::MatrixXd::Constant(n, n, 3.0);
    lowerGramian(M, G);
    const Eigen::MatrixXd ref = M.transpose() * M;
    const Eigen::MatrixXd lower = G.triangularView<Eigen::Lower>();
    EXPECT_LT((lower - Eigen::MatrixXd(ref.triangularView<Eigen::Lower>())).norm(), 1e-12 * ref.norm()) << n;
    if (n > 1) EXPECT_EQ(G(0, n - 1), 3.0) << n;  // the strict upper triangle is left alone
  }
}

// A spacetime-like system: dense diagonal blocks of varying size, dense blocks one frame out,
// and two frames out a scaled selection (a vertex coupled with itself; some vertices absent),
// except one block with a dense coupling and one with none. Solved against a dense LDLT, with
// right-hand sides dense and zero in their first blocks (the forward pass starts later for those).
TEST(BlockBanded, CholeskyOfAnAccelerationBandMatchesTheDenseSolve) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> U(-1, 1);
  const std::vector<int> sizes = {50, 52, 49, 51, 50, 48, 53, 50, 47};
  const int T = int(sizes.size());
  std::vector<int> off;
  int n = 0;
  for (int s : sizes) {
    off.push_back(n);
    n += s;
  }
  Eigen::MatrixXd Dense = Eigen::MatrixXd::Zero(n, n);
  for (int t = 0; t < T; t++) {
    Eigen::MatrixXd D = Eigen::MatrixXd::NullaryExpr(sizes[t], sizes[t], [&]() { return U(rng); });
    Dense.block(off[t], off[t], sizes[t], sizes[t]) = D * D.transpose();
    if (t + 1 < T) {
      const Eigen::MatrixXd C = Eigen::MatrixXd::NullaryExpr(sizes[t], sizes[t + 1], [&]() { return 0.3 * U(rng); });
      Dense.block(off[t], off[t + 1], sizes[t], sizes[t + 1]) = C;
      Dense.block(off[t + 1], off[t], sizes[t + 1], sizes[t]) = C.transpose();
    }
    if (t + 2 < T && t != 5) {
      Eigen::MatrixXd C = Eigen::MatrixXd::Zero(sizes[t], sizes[t + 2]);
      if (t == 3) {
        C = Eigen::MatrixXd::NullaryExpr(sizes[t], sizes[t + 2], [&]() { return 0.2 * U(rng); });
      } else {
        for (int j = 0; j < sizes[t + 2]; j++)
          if (j % 7 != 3 && j < sizes[t]) C((j * 5 + t) % sizes[t], j) = 2.0 + U(rng);
      }
      Dense.block(off[t], off[t + 2], sizes[t], sizes[t + 2]) = C;
      Dense.block(off[t + 2], off[t], sizes[t + 2], sizes[t]) = C.transpose();
    }
  }
  Dense.diagonal().array() += 40.0;
  ASSERT_GT(Dense.llt().matrixL().toDenseMatrix().diagonal().minCoeff(), 0.0);
  BlockBandedMatrix A;
  A.resize(sizes);
  for (int t = 0; t < T; t++) {
    A.diag[t] = Dense.block(off[t], off[t], sizes[t], sizes[t]);
    if (t + 1 < T) A.up1[t] = Dense.block(off[t], off[t + 1], sizes[t], sizes[t + 1]);
    if (t + 2 < T) A.up2[t] = Dense.block(off[t], off[t + 2], sizes[t], sizes[t + 2]);
  }
  // three dense columns, then Woodbury-like ones: nonzero in one block only (4: in the first), or none
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, 6);
  b.leftCols(3) = Eigen::MatrixXd::NullaryExpr(n, 3, [&]() { return U(rng); });
  b.block(off[4], 3, sizes[4], 1) = Eigen::VectorXd::NullaryExpr(sizes[4], [&]() { return U(rng); });
  b.block(off[0], 4, sizes[0], 1) = Eigen::VectorXd::NullaryExpr(sizes[0], [&]() { return U(rng); });
  std::vector<Eigen::MatrixXd> rhs;
  for (int t = 0; t < T; t++) rhs.push_back(b.block(off[t], 0, sizes[t], 6));
  BlockBandedCholesky chol;
  ASSERT_TRUE(chol.factorize(A));
  chol.solveInPlace(rhs);
  const Eigen::MatrixXd x = Dense.ldlt().solve(b);
  for (int t = 0; t < T; t++) EXPECT_LT((rhs[t] - x.block(off[t], 0, sizes[t], 6)).norm(), 1e-10 * x.norm()) << t;
  for (int t = 0; t < T; t++) EXPECT_EQ(rhs[t].col(5).norm(), 0.0) << t;
  // a caller's scratch serves solve after solve: used first on the last blocks (other sizes, one
  // column), it gives the solve of a fresh one to the bit
  SolveScratch scratch;
  BlockBandedMatrix tail;
  tail.resize(std::vector<int>(sizes.begin() + 4, sizes.end()));
  for (int t = 0; t < tail.blocks(); t++) {
    tail.diag[t] = A.diag[t + 4];
    tail.up1[t] = A.up1[t + 4];
    tail.up2[t] = A.up2[t + 4];
  }
  BlockBandedCholesky cholTail;
  ASSERT_TRUE(cholTail.factorize(tail));
  std::vector<Eigen::MatrixXd> other;
  for (int t = 4; t < T; t++) other.push_back(b.block(off[t], 1, sizes[t], 1));
  cholTail.solveInPlace(other, scratch);
  std::vector<Eigen::MatrixXd> again;
  for (int t = 0; t < T; t++) again.push_back(b.block(off[t], 0, sizes[t], 6));
  chol.solveInPlace(again, scratch);
  for (int t = 0; t < T; t++) EXPECT_TRUE(again[t] == rhs[t]) << t;
  // the factors' bytes: the dense L_tt^-1 and L_{t+1,t}, the dense L_{t+2,t} of the band that does
  // not select (3), a row and a value per column of the others (5's is zero)
  size_t expected = 0;
  for (int t = 0; t < T; t++) {
    expected += size_t(sizes[t]) * sizes[t] * sizeof(double);
    if (t + 1 < T) expected += size_t(sizes[t + 1]) * sizes[t] * sizeof(double);
    if (t + 2 < T && t == 3) expected += size_t(sizes[t + 2]) * sizes[t] * sizeof(double);
    if (t + 2 < T && t != 3) expected += size_t(sizes[t + 2]) * (sizeof(int) + sizeof(double));
  }
  EXPECT_EQ(chol.bytes(), expected);
}

// Every residual's Jacobian against central finite differences.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "solver/residuals.h"

using namespace duet;

namespace {
std::mt19937 rng(17);
Eigen::Vector3d rand3() {
  std::uniform_real_distribution<double> U(-1, 1);
  return {U(rng), U(rng), U(rng)};
}
// d f / d x_k for a scalar function of one 3-vector
Eigen::Vector3d numericGradient(const std::function<double(const Eigen::Vector3d&)>& f, Eigen::Vector3d x) {
  Eigen::Vector3d g;
  const double h = 1e-6;
  for (int k = 0; k < 3; k++) {
    Eigen::Vector3d xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    g[k] = (f(xp) - f(xm)) / (2 * h);
  }
  return g;
}
}  // namespace

TEST(Residuals, BoneAndContactJacobians) {
  for (int n = 0; n < 50; n++) {
    const Eigen::Vector3d a = rand3(), b = rand3();
    Eigen::Vector3d ja, jb;
    boneResidual(a, b, 0.3, &ja, &jb);
    EXPECT_LT((ja - numericGradient([&](const Eigen::Vector3d& x) { return boneResidual(x, b, 0.3); }, a)).norm(), 1e-7);
    EXPECT_LT((jb - numericGradient([&](const Eigen::Vector3d& x) { return boneResidual(a, x, 0.3); }, b)).norm(), 1e-7);
    contactResidual(a, b, 0.1, &ja, &jb);
    EXPECT_LT((ja - numericGradient([&](const Eigen::Vector3d& x) { return contactResidual(x, b, 0.1); }, a)).norm(), 1e-7);
  }
}

TEST(Residuals, CapsuleJacobianWhileOverlapping) {
  int overlapping = 0;
  for (int n = 0; n < 200; n++) {
    Eigen::Vector3d p[4] = {rand3() * 0.3, rand3() * 0.3, rand3() * 0.3, rand3() * 0.3};
    const double u = 0.3, v = 0.6, sep = 0.8;
    Eigen::Matrix<double, 3, 4> J;
    const double r = capsuleResidual(p[0], p[1], p[2], p[3], u, v, sep, &J);
    if (r >= 0) continue;  // not overlapping: J is zero by definition
    overlapping++;
    for (int k = 0; k < 4; k++) {
      const auto f = [&](const Eigen::Vector3d& x) {
        Eigen::Vector3d q[4] = {p[0], p[1], p[2], p[3]};
        q[k] = x;
        return capsuleResidual(q[0], q[1], q[2], q[3], u, v, sep);
      };
      EXPECT_LT((J.col(k) - numericGradient(f, p[k])).norm(), 1e-6) << k;
    }
  }
  EXPECT_GT(overlapping, 50);
}

TEST(Residuals, LaplacianAccelerationVelocityAndBalanceAreLinearWithTheStatedCoefficients) {
  const std::vector<double> w = {0.5, 0.3, 0.2};
  const Eigen::Vector3d pj = rand3(), delta = rand3();
  std::vector<Eigen::Vector3d> nb = {rand3(), rand3(), rand3()};
  for (int c = 0; c < 3; c++) {
    // d r_c / d pj_c = 1, d r_c / d nb_k,c = -w_k
    const auto fj = [&](const Eigen::Vector3d& x) { return laplacianResidual(x, nb, w, delta)[c]; };
    EXPECT_LT((numericGradient(fj, pj) - Eigen::Vector3d::Unit(c)).norm(), 1e-7);
    for (int k = 0; k < 3; k++) {
      const auto fk = [&](const Eigen::Vector3d& x) { auto q = nb; q[k] = x; return laplacianResidual(pj, q, w, delta)[c]; };
      EXPECT_LT((numericGradient(fk, nb[k]) + w[k] * Eigen::Vector3d::Unit(c)).norm(), 1e-7);
    }
  }
  Eigen::Vector3d x[3] = {rand3(), rand3(), rand3()}, ref[3] = {rand3(), rand3(), rand3()};
  double a[3];
  accelerationResidual(x, ref, 2.0, 3.0, a);
  EXPECT_NEAR(a[0] + a[1] + a[2], 0.0, 1e-12);  // a constant displacement has no acceleration
  for (int k = 0; k < 3; k++) {
    const auto f = [&](const Eigen::Vector3d& y) { Eigen::Vector3d q[3] = {x[0], x[1], x[2]}; q[k] = y; return accelerationResidual(q, ref, 2.0, 3.0)[1]; };
    EXPECT_LT((numericGradient(f, x[k]) - a[k] * Eigen::Vector3d::Unit(1)).norm(), 1e-7);
  }
  // uniform spacing: the plain second difference
  accelerationResidual(x, ref, 1.0, 1.0, a);
  EXPECT_DOUBLE_EQ(a[0], 1.0);
  EXPECT_DOUBLE_EQ(a[1], -2.0);
  // velocity of the displacement, nodes 2 frames apart
  const Eigen::Vector3d v0 = rand3(), v1 = rand3(), r0 = rand3(), r1 = rand3();
  for (int c = 0; c < 3; c++) {
    const auto f0 = [&](const Eigen::Vector3d& y) { return velocityResidual(y, v1, r0, r1, 2.0)[c]; };
    const auto f1 = [&](const Eigen::Vector3d& y) { return velocityResidual(v0, y, r0, r1, 2.0)[c]; };
    EXPECT_LT((numericGradient(f0, v0) + 0.5 * Eigen::Vector3d::Unit(c)).norm(), 1e-7);
    EXPECT_LT((numericGradient(f1, v1) - 0.5 * Eigen::Vector3d::Unit(c)).norm(), 1e-7);
  }
  EXPECT_LT(velocityResidual(v0, v1, v0 + r0, v1 + r0, 2.0).norm(), 1e-12) << "a constant displacement has no velocity";
  const std::vector<Eigen::Vector3d> p = {rand3(), rand3()};
  const std::vector<double> m = {0.7, 0.3};
  const auto fb = [&](const Eigen::Vector3d& y) { auto q = p; q[0] = y; return balanceResidual(q, m, {0.1, 0.2})[1]; };
  EXPECT_LT((numericGradient(fb, p[0]) - Eigen::Vector3d(0, 0, 0.7)).norm(), 1e-7);
}

// Tests of the Laplacian term's rotation fit (terms/laplacian_term.h): R = argmax tr(R^T A) over
// rotations, against the rotation of A's singular value decomposition (Kabsch: U diag(1, 1, det)
// V^T with A = U S V^T), warm-started as the solver starts it (the last iteration's rotation) and
// from the identity, for full-rank neighbourhoods and planar ones (rank 2: a flat ring of edges).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "solver/terms/laplacian_term.h"

using namespace duet;

namespace {

// the fit ends on a step under 1e-7 rad (not applied): 8e-8 and 9e-8 at worst in the two tests
constexpr double kFitAccuracy = 3e-7;

Eigen::Matrix3d kabschRotation(const Eigen::Matrix3d& A) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() > 0 ? 1.0 : -1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

Eigen::Quaterniond randomRotation(std::mt19937& rng, double maxAngle) {
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(maxAngle * std::abs(u(rng)), axis));
}

// A = R_true S: S symmetric positive semi-definite with eigenvalues in [0.2, 2] (0 for one of
// them when planar), the covariance of a neighbourhood turned by R_true and stretched by S.
Eigen::Matrix3d covariance(std::mt19937& rng, const Eigen::Quaterniond& truth, bool planar) {
  std::uniform_real_distribution<double> sigma(0.2, 2.0);
  const Eigen::Matrix3d Q = randomRotation(rng, 3.14159).toRotationMatrix();
  const Eigen::Vector3d s(sigma(rng), sigma(rng), planar ? 0.0 : sigma(rng));
  return truth.toRotationMatrix() * Q * s.asDiagonal() * Q.transpose();
}

// fits of A = R S for 2000 random rotations R up to maxAngle, every planarEvery-th planar, each
// started from warmStart(R): the rotation of A's SVD to the fit's accuracy, and a unit quaternion
void expectFitsOfTheSvdRotation(
    unsigned seed, double maxAngle, int planarEvery,
    const std::function<Eigen::Quaterniond(std::mt19937&, const Eigen::Quaterniond&)>& warmStart) {
  std::mt19937 rng(seed);
  for (int i = 0; i < 2000; i++) {
    const bool planar = i % planarEvery == 0;
    const Eigen::Quaterniond truth = randomRotation(rng, maxAngle);
    const Eigen::Matrix3d A = covariance(rng, truth, planar);
    Eigen::Quaterniond q = warmStart(rng, truth);
    fitRotation(A, q);
    const double err = (q.toRotationMatrix() - kabschRotation(A)).cwiseAbs().maxCoeff();
    ASSERT_LT(err, kFitAccuracy) << "case " << i << (planar ? " (planar)" : "");
    ASSERT_NEAR(q.norm(), 1.0, 1e-12);
  }
}

}  // namespace

TEST(RotationFit, WarmStartedItFindsTheRotationOfTheSvd) {
  // the solver's start: the previous iteration's rotation, a few degrees off
  expectFitsOfTheSvdRotation(7, 3.14159, 3, [](std::mt19937& rng, const Eigen::Quaterniond& truth) {
    return Eigen::Quaterniond(randomRotation(rng, 0.2) * truth);
  });
}

TEST(RotationFit, FromTheIdentityItFindsRotationsUpToNinetyDegrees) {
  expectFitsOfTheSvdRotation(11, 1.5, 4,
                             [](std::mt19937&, const Eigen::Quaterniond&) { return Eigen::Quaterniond::Identity(); });
}

TEST(RotationFit, AnExactRotationIsKeptAsItIs) {
  std::mt19937 rng(3);
  for (int i = 0; i < 100; i++) {
    const Eigen::Quaterniond truth = randomRotation(rng, 3.14159);
    Eigen::Quaterniond q = truth;
    fitRotation(truth.toRotationMatrix(), q);
    EXPECT_LT((q.toRotationMatrix() - truth.toRotationMatrix()).cwiseAbs().maxCoeff(), 1e-14);
  }
}

// fitRotations runs four fits side by side and drops the finished ones between passes: each of a
// batch (every count from 0 to 41, so every number of spare lanes) must come out as it does alone,
// to the bit, with fits that end after one step, after several and after gradient steps mixed.
TEST(RotationFit, FitsSideBySideEndAsEachDoesAlone) {
  std::mt19937 rng(19);
  std::vector<Eigen::Matrix3d> A;
  std::vector<Eigen::Quaterniond> start;
  for (int i = 0; i < 41; i++) {
    const Eigen::Quaterniond truth = randomRotation(rng, 3.14159);
    A.push_back(covariance(rng, truth, i % 5 == 0));
    // near the answer, or far from it (the identity: gradient steps first for large angles)
    start.push_back(i % 3 == 0 ? Eigen::Quaterniond::Identity()
                               : Eigen::Quaterniond(randomRotation(rng, 0.05) * truth));
  }
  std::vector<Eigen::Quaterniond> alone = start;
  for (size_t i = 0; i < A.size(); i++) fitRotation(A[i], alone[i]);
  std::vector<int> scratch;
  for (int n = 0; n <= int(A.size()); n++) {
    std::vector<Eigen::Quaterniond> batch(start.begin(), start.begin() + n);
    fitRotations(A.data(), batch.data(), n, scratch);
    for (int i = 0; i < n; i++)
      ASSERT_TRUE(batch[size_t(i)].coeffs() == alone[size_t(i)].coeffs()) << "fit " << i << " of " << n;
  }
  // the batch's fits are the rotations, not the starts left as they were
  EXPECT_GT((alone[1].coeffs() - start[1].coeffs()).norm(), 1e-6);
}

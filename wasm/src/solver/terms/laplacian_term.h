// Duet solver - the Laplacian deformation term and the ground anchoring, one class.
// SPDX-License-Identifier: GPL-3.0-or-later
//
//   E_L = w sum_frames sum_rows |L_i x_i - delta'_i|^2          (metres^2)
//   L_i x_i = x_i - sum_k w_ik x_k  (laplacian.h), w = Weights::laplacian on scene vertices,
//   Weights::laplacian x Weights::ground on the fixed ground points' rows (the anchoring).
// delta' are the reference Laplacian coordinates with every edge scaled by its vertices' scales
// (edgeScale, targets.h), so a uniformly scaled body costs nothing; with rotationInvariant each
// neighbourhood's fitted rotation turns them (ARAP-style local step), which is what lets a bone
// turn without fighting its neighbours. Ground rows keep the world frame: the floor does not turn.
// The matrix L^T L is constant; the targets change per iteration and so does the energy's.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "solver/terms/term.h"

namespace duet {

class LaplacianTerm : public WeightedTerm {
 public:
  enum Rows { SceneVertices, GroundPoints };
  LaplacianTerm(const Settings& settings, Rows rows);
  void addConstant(const ProblemState& s, NormalEquations& eq) const override;
  void localStep(const ProblemState& s, LocalStep& step) override;
  double energy(const ProblemState& s) const override;

 private:
  int first(const ProblemState& s) const { return rows_ == SceneVertices ? 0 : s.V; }
  int last(const ProblemState& s) const { return rows_ == SceneVertices ? s.V : s.M; }
  Rows rows_;
  bool rotates_;
  std::vector<Eigen::Vector3d> target_;  // per block and row: this iteration's delta'
  // per block and row: delta' before the fitted rotation, for the morph restMu_ (it depends on
  // the reference, the scales and the morph, not on the positions: the same every iteration)
  std::vector<Eigen::Vector3d> restTarget_;
  double restMu_ = -1;
  std::vector<Eigen::Quaterniond> rotation_;  // per block and row: the fitted rotation (warm start)
  std::vector<double> refMesh_;
  // per row of the block in hand: its covariance, sum_k w_k x_k, and the fits still running
  std::vector<Eigen::Matrix3d> cov_;
  std::vector<Eigen::Vector3d> neighbourSum_;
  std::vector<int> fitting_;
};

// The rotation R maximising tr(R^T A), warm-started from q (exposed for its test).
void fitRotation(const Eigen::Matrix3d& A, Eigen::Quaterniond& q);
// The same for n fits, q[j] fitted to A[j]; active is scratch space.
void fitRotations(const Eigen::Matrix3d* A, Eigen::Quaterniond* q, int n, std::vector<int>& active);

}  // namespace duet

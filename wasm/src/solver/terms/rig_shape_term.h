// Duet solver - the rig shape term: a character retargeted onto a user's rig takes the rig's
// rigid shapes (its pelvis, its chest with the shoulders, a spine of fewer joints), not only
// its bone lengths.
// SPDX-License-Identifier: GPL-3.0-or-later
//
//   E_S = wS sum_frames sum_clusters sum_points |(x_i - x_r) - R_c k_i o_i|^2           (metres^2)
//     x_r the cluster's root vertex (the rig joint), x_i a point (a mapped rig joint held at a
//     fixed offset in the root's frame, core/rig/shape.js), o_i its rest offset from the rig's
//     rest pose (SceneInput::shapeClusters, metres), k_i the user's scale of the point's segment
//     (character x segment, as the bones'), wS = Weights::rigShape.
// R_c is each cluster's best rotation at the current positions (shape matching: the polar part
// of sum_i (x_i - x_r) (k_i o_i)^T), found in the local step; then E_S is quadratic in x with
// the constant matrix of a bone per point, and its gradient with R_c fixed is the exact one (R_c
// is optimal), which is also what Gauss-Newton takes: no direction linearisation. With the
// capture's own skeleton as the rig every cluster is satisfied by the reference (a joint's
// children sit at fixed offsets in its frame), so the term costs nothing there.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "solver/terms/term.h"

namespace duet {

class RigShapeTerm : public Term {
 public:
  explicit RigShapeTerm(const Settings& st) : w_(st.weights.rigShape) {}
  void appendKey(const ProblemState&, std::string& key) const override { appendNumber(key, w_); }
  void addConstant(const ProblemState& s, NormalEquations& eq) const override;
  void localStep(const ProblemState& s, LocalStep& step) override;
  double energy(const ProblemState& s) const override;

 private:
  double w_;
  std::vector<Eigen::Vector3d> target_;  // per block and cluster point: R_c k_i o_i
};

// The rotation R minimising sum_i |d_i - R o_i|^2 given A = sum_i d_i o_i^T (polar part of A).
Eigen::Matrix3d bestRotation(const Eigen::Matrix3d& A);

}  // namespace duet

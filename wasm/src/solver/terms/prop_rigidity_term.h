// Duet solver - a moving prop stays rigid: the distances between its sample points.
// SPDX-License-Identifier: GPL-3.0-or-later
//
//   E_R = wR sum_frames sum_moving props sum_pairs (a, b) (|x_a - x_b| - k d_ab)^2        (metres^2)
//   d_ab = |r_a - r_b| in the frame's reference (a prop's points are rigid in the input), k the
//   prop's scale (Targets::vertexScale: its scaleWith character's, or 1) under the morph.
// All pairs of a prop's points: its shape, not only its edges, is held (a box cannot shear).
// A fixed prop's points are hard constraints (Targets::planted) and need no term.
// Local step: the target k d_ab n along the current n = (x_a - x_b) / |x_a - x_b| (constant
// matrix wR per pair); Gauss-Newton linearises along n, as the bones do (distance_terms.h).
#pragma once

#include "solver/terms/term.h"

namespace duet {

class PropRigidityTerm : public WeightedTerm {
 public:
  explicit PropRigidityTerm(const Settings& st) : WeightedTerm(st.weights.rigid) {}
  void addConstant(const ProblemState& s, NormalEquations& eq) const override;
  void localStep(const ProblemState& s, LocalStep& step) override;
  double energy(const ProblemState& s) const override;
};

}  // namespace duet

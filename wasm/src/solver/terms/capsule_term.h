// Duet solver - capsule separation (collision) of bone pairs.
// SPDX-License-Identifier: GPL-3.0-or-later
//
//   E_K = wK sum_active (max(0, s - |c1 - c2|))^2                                    (metres^2)
//   c1 = a + u (b - a), c2 = c + v (d - c) at the closest points (u, v) found when the pair
//   joined; s = min(r1 + r2, d_ref min(1, pair scale)), d_ref the pair's segment distance in
//   the reference frame: only overlap beyond the input's own is penalised (pairs the capture has
//   in contact may stay as close as they are there; shrunk pairs as their scaled distance).
//   Radii: Targets::boneRadius under the morph.
// A pair joins when its capsules overlap (not on the first iteration: the initial guess has
// unscaled bodies with scaled radii) and then keeps its term, on the same closest points, for
// the rest of the problem: held at its distance once separated, so the active set does not flip
// between iterations and the system changes only when a pair joins. Local step: target
// max(|g|, s) n along n = g / |g|, g = c1 - c2; Gauss-Newton linearises along n.
#pragma once

#include "solver/terms/term.h"

namespace duet {

class CapsuleTerm : public WeightedTerm {
 public:
  explicit CapsuleTerm(const Settings& st) : WeightedTerm(st.weights.collision), on_(st.collisions) {}
  // its rows come and go with the active set (Extra, not the constant part): no share in the key
  void appendKey(const ProblemState&, std::string&) const override {}
  void localStep(const ProblemState& s, LocalStep& step) override;
  double energy(const ProblemState& s) const override;

 private:
  struct Active {
    int pair;
    double u, v;
    double allowed;  // s of the last local step
  };
  bool on_;
  std::vector<std::vector<Active>> active_;  // per block
  std::vector<Eigen::Array3d> boxLo_, boxHi_;
};

}  // namespace duet

// Duet solver - the bodies' capsules kept out of the props' shapes: a mesh prop's convex hull, else its box.
// SPDX-License-Identifier: GPL-3.0-or-later
//
//   E_P = wK sum_frames sum_active (bone, prop) (max(0, s - d))^2                       (metres^2)
//   d = +-|c - q|: the capsule's axis point c = a + u (b - a) against the shape's point q (on the
//   box, or projected on the hull's nearest / farthest plane: geometry/prop_shape.h), held as
//   q = sum_k w_k corner_k (trilinear weights of its fractions on the box, geometry/prop_box.h),
//   + when c is on the outer side of q's face, - inside; n = (c - q) / d. s = r - max(0, r_ref - d_ref): the capsule
//   radius r (Targets::boneRadius under the morph) less the input's own depth at that frame (r_ref, d_ref: unscaled
//   radius, reference distance), so a hand that grips a box may press into it as much as the input's did, no more.
// A point of contact joins where the capsule is deepest within s of the box (not on the first
// iteration, as the capsule pairs: terms/capsule_term.h) and keeps its u and box point for the rest
// of the problem, so its coefficients stay fixed for the Woodbury solve; a capsule that turns or
// slides along the box gets another point where it goes deepest (up to 3 per capsule and prop,
// 0.15 apart along it or 3 cm apart on the box). Local step:
// target max(d, s) n for c - q; Gauss-Newton linearises along n. A fixed prop's corners are fixed: only the body
// moves. Weight: Weights::propCollision, stronger than the capsule pairs': a prop's contact points pull its surface
// toward the hands (the contact term), which the capsule pairs between bodies do not face.
#pragma once

#include <array>

#include "solver/terms/term.h"

namespace duet {

class PropCollisionTerm : public WeightedTerm {
 public:
  explicit PropCollisionTerm(const Settings& st) : WeightedTerm(st.weights.propCollision), on_(st.collisions) {}
  // its rows come and go with the active set (Extra, not the constant part): no share in the key
  void appendKey(const ProblemState&, std::string&) const override {}
  void localStep(const ProblemState& s, LocalStep& step) override;
  double energy(const ProblemState& s) const override;

 private:
  struct Active {
    int prop, bone, slot;
    double u;
    std::array<double, 3> fraction;
    int face;
    double allowed;
  };
  bool on_;
  std::vector<std::vector<Active>> active_;  // per block
};

}  // namespace duet

// Duet solver - the user's pinned contacts: two joints held at their captured distance.
// SPDX-License-Identifier: GPL-3.0-or-later
//
//   E_N = sum_pins sum_frames w_p phi_p(f) (|x_a - x_b| - l_p(f))^2                    (metres^2)
//     l_p(f) = s |X_a(f) - X_b(f)| with X the input (captured) positions and s the mean of
//     a's and b's user scales (Targets::contactScale, as the automatic contacts of
//     distance_terms.h keep theirs), or the pin's own distance (metres) when it gives one;
//     phi_p = 1 on the pin's frames [from, to], fading as a posture edit does outside them:
//     1 - k / (fade + 1) at k frames before from (fadeIn) or after to (fadeOut), 0 beyond;
//     w_p the pin's weight or Weights::pin.
// A pin is the user saying "these two touch here" where the automatic contacts (pairs closer
// than 25 cm) do not hold them, or hold them too weakly against the scaling: a hand on a
// shoulder across characters of different sizes. Local step: the current direction n of
// d = x_a - x_b gives the target l n (w |d - l n|^2, constant matrix); Gauss-Newton linearises
// along n. During a morph the scaled distance moves from the input's (l at s = 1).
#pragma once

#include "solver/terms/term.h"

namespace duet {

// The weight of pin p at frame f (0 outside its range and fades).
double pinWeight(const PinContact& p, double defaultWeight, int f);

class PinContactTerm : public WeightedTerm {
 public:
  explicit PinContactTerm(const Settings& st) : WeightedTerm(st.weights.pin), pins_(&st.pins) {}
  void appendKey(const ProblemState& s, std::string& key) const override;
  void addConstant(const ProblemState& s, NormalEquations& eq) const override;
  void localStep(const ProblemState& s, LocalStep& step) override;
  double energy(const ProblemState& s) const override;

 private:
  // l_p(f) at morph mu (1: the scaled target)
  double pinDistance(const ProblemState& s, const PinContact& p, int f, double mu) const;
  // fn(node t, frame f, pin p, weight w) for every pin row with a weight in this problem
  template <class Fn>
  void forEachPinRow(const ProblemState& s, Fn&& fn) const {
    for (int b = 0; b < s.blocks(); b++) {
      const int t = s.blockNode[b];
      const int f = s.frameOf(t);
      for (const PinContact& p : *pins_) {
        const double w = pinWeight(p, w_, f);
        if (w != 0) fn(t, f, p, w);
      }
    }
  }
  const std::vector<PinContact>* pins_;
};

}  // namespace duet

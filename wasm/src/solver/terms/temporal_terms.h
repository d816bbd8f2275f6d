// Duet solver - the two temporal terms: acceleration and velocity of the displacement
// D = X - N over consecutive nodes, N the naive retarget (Targets::naive: the input scaled about
// each character's root; frames as the time unit; keyframes are unevenly spaced).
// SPDX-License-Identifier: GPL-3.0-or-later
//
//   E_A = wA sum_triples (h1 + h2) / 2 |D''|^2,  D'' = 2/(h1+h2) ((D2-D1)/h2 - (D1-D0)/h1)
//   E_V = wV sum_pairs h |D'|^2,                  D'  = (D1 - D0) / h          (metres^2 / frame^3)
// over every triple (pair) touching a free node; fixed nodes (keyframes, a window's context
// frames) hold the free ones to the motion around them. The acceleration term (the paper's)
// barely sees slow drift: a sway of angular frequency w (radians per frame) costs it w^2 times
// what it costs the velocity term (w^2 ~ 0.04 for a one-second sway), and such sways were most
// of eq. 6's excess over the naive retarget (BENCHMARKS.md). Measured from the unscaled input
// (D = X - X_ref) the terms kept the input's detail at the input's size, where a character
// scaled by s should have s times it: that alone capped the detail kept near 1 - |1 - s| / s.
// Both are linear with constant targets: the matrix is constant, the targets (N) are in the
// constant right-hand side, which depends on the scales and is rebuilt with every problem.
#pragma once

#include "solver/terms/term.h"

namespace duet {

class AccelerationTerm : public WeightedTerm {
 public:
  explicit AccelerationTerm(const Settings& st) : WeightedTerm(st.weights.acceleration) {}
  void addConstant(const ProblemState& s, NormalEquations& eq) const override;
  double energy(const ProblemState& s) const override;
  // the second-difference coefficients of nodes h1 and h2 frames apart
  static void coefficients(double h1, double h2, double a[3]) {
    a[0] = 2.0 / (h1 * (h1 + h2));
    a[1] = -2.0 / (h1 * h2);
    a[2] = 2.0 / (h2 * (h1 + h2));
  }
};

class VelocityTerm : public WeightedTerm {
 public:
  explicit VelocityTerm(const Settings& st) : WeightedTerm(st.weights.velocity) {}
  void addConstant(const ProblemState& s, NormalEquations& eq) const override;
  double energy(const ProblemState& s) const override;
};

}  // namespace duet

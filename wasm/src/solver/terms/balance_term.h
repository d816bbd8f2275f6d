// Duet solver - balance: each character's centre of gravity over its support polygon.
// SPDX-License-Identifier: GPL-3.0-or-later
//
//   E_Bal = wBal sum_active |CoG_xz - CoP|^2,  CoG = sum_i m_i x_i                    (metres^2)
// m_i: Preprocessed::massWeights (the segments' mass at their vertices, sum 1); CoP: the point
// of the support polygon (the planted feet's contacts, 4 cm around each, and the vertices resting
// on a fixed prop: a seat, solver/prop_support.h) closest to the CoG, fixed in the local step.
// x and z only: height does not tip a body over. A character found off balance keeps its term for
// the rest of the problem (as capsule pairs do).
#pragma once

#include "solver/terms/term.h"

namespace duet {

constexpr double kFootHalfWidth = 0.04;  // metres: support area around a planted contact

class BalanceTerm : public WeightedTerm {
 public:
  explicit BalanceTerm(const Settings& st) : WeightedTerm(st.weights.balance), on_(st.balance) {}
  // its rows come and go with the active set (Extra, not the constant part): no share in the key
  void appendKey(const ProblemState&, std::string&) const override {}
  void localStep(const ProblemState& s, LocalStep& step) override;
  double energy(const ProblemState& s) const override;

 private:
  struct Active {
    int character;
    Eigen::Vector2d cop;  // of the last local step
  };
  bool on_;
  std::vector<std::vector<Active>> active_;  // per block
};

}  // namespace duet

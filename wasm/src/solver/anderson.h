// Duet solver - Anderson acceleration of a fixed-point iteration x <- G(x) (Walker and Ni 2011;
// for local-global geometry solvers, Peng et al. 2018).
// SPDX-License-Identifier: GPL-3.0-or-later
//
// With f = G(x) - x and the differences of the last m pairs (dF, dG):
//   theta = argmin |f_k - dF theta|^2,   x_{k+1} = G(x_k) - dG theta.
// Local-global takes many small steps along the same slow directions (stiff bones against the
// mesh); the combination extrapolates along them. The caller keeps it safe by checking the
// objective at the accelerated point and falling back to G(x_k) (reset()) when it grew.
#pragma once

#include <deque>

#include <Eigen/Core>

namespace duet {

class AndersonAcceleration {
 public:
  explicit AndersonAcceleration(int history) : m_(history) {}
  // x: the current iterate, g: G(x). Returns the next iterate (g until a difference is known).
  Eigen::VectorXd next(const Eigen::VectorXd& x, const Eigen::VectorXd& g);
  void reset();

 private:
  int m_;
  Eigen::VectorXd fPrev_, gPrev_;
  std::deque<Eigen::VectorXd> dF_, dG_;
};

}  // namespace duet

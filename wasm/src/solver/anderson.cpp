// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/anderson.h"

#include <Eigen/Cholesky>

namespace duet {

Eigen::VectorXd AndersonAcceleration::next(const Eigen::VectorXd& x, const Eigen::VectorXd& g) {
  Eigen::VectorXd f = g - x;
  if (fPrev_.size() == f.size()) {
    dF_.push_back(f - fPrev_);
    dG_.push_back(g - gPrev_);
    if (int(dF_.size()) > m_) {
      dF_.pop_front();
      dG_.pop_front();
    }
  }
  fPrev_ = f;
  gPrev_ = g;
  const int k = int(dF_.size());
  if (k == 0) return g;
  // normal equations of the small least-squares problem, with a relative ridge against
  // nearly parallel differences
  Eigen::MatrixXd M(k, k);
  Eigen::VectorXd r(k);
  for (int i = 0; i < k; i++) {
    r(i) = dF_[i].dot(f);
    for (int j = 0; j <= i; j++) M(i, j) = M(j, i) = dF_[i].dot(dF_[j]);
  }
  M.diagonal().array() += 1e-10 * M.diagonal().maxCoeff() + 1e-300;
  const Eigen::VectorXd theta = M.ldlt().solve(r);
  Eigen::VectorXd out = g;
  for (int i = 0; i < k; i++) out -= theta(i) * dG_[i];
  return out;
}

void AndersonAcceleration::reset() {
  dF_.clear();
  dG_.clear();
  fPrev_.resize(0);
  gPrev_.resize(0);
}

}  // namespace duet

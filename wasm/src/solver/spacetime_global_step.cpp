// Duet solver - the local-global global step with the active capsule and balance terms: the
// Woodbury identity around the constant factorisation, or a new factorisation when many are active.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/spacetime_problem.h"

#include <stdexcept>

#include <Eigen/Cholesky>

namespace duet {

// (A0 + sum_j w_j u_j u_j^T) x = b by the Woodbury identity around A0's factors:
//   x = x0 - Z (W^-1 + U^T Z)^-1 U^T x0,  x0 = A0^-1 b,  Z = A0^-1 U,
// per coordinate over the terms acting on it. A term's coefficients stay fixed while it is
// active (capsule pairs keep their closest points, and a pair whose points move is a new term
// with a new key; balance its mass weights), so its column of Z is solved once, when it joins;
// an iteration then costs one solve and k x k algebra.
void SpacetimeProblem::solveWoodbury(const BlockBandedCholesky& chol0, std::vector<Eigen::MatrixXd>& b) {
  const int B = int(b.size());
  std::vector<int> column(extra_.size());
  std::vector<int> joining;
  for (size_t j = 0; j < extra_.size(); j++) {
    auto it = zColumn_.find(extra_[j].key);
    if (it == zColumn_.end()) {
      joining.push_back(int(j));
      column[j] = -1;
    } else
      column[j] = it->second;
  }
  if (!joining.empty()) {
    const int K0 = z_.empty() ? 0 : int(z_[0].cols()), n = int(joining.size());
    std::vector<Eigen::MatrixXd> u(B);
    for (int k = 0; k < B; k++) u[k].setZero(state_.blockSize[k], n);
    for (int q = 0; q < n; q++)
      for (const Coef& c : extra_[joining[q]].coefs)
        if (state_.var(c.node, c.vertex) >= 0) u[state_.nodeBlock[c.node]](state_.var(c.node, c.vertex), q) += c.c;
    chol0.solveInPlace(u, solveScratch_);
    z_.resize(B);
    for (int k = 0; k < B; k++) {
      z_[k].conservativeResize(state_.blockSize[k], K0 + n);
      z_[k].rightCols(n) = u[k];
    }
    for (int q = 0; q < n; q++) {
      zColumn_[extra_[joining[q]].key] = K0 + q;
      column[joining[q]] = K0 + q;
    }
  }
  chol0.solveInPlace(b, solveScratch_);
  // u^T v: a term's coefficients against column col of the stacked vector v
  auto dot = [&](const Extra& e, const std::vector<Eigen::MatrixXd>& v, int col) {
    double d = 0;
    for (const Coef& c : e.coefs) {
      const int i = state_.var(c.node, c.vertex);
      if (i >= 0) d += c.c * v[state_.nodeBlock[c.node]](i, col);
    }
    return d;
  };
  for (int coord = 0; coord < 3; coord++) {
    std::vector<int> J;
    for (size_t j = 0; j < extra_.size(); j++)
      if (extra_[j].mask & (1 << coord)) J.push_back(int(j));
    if (J.empty()) continue;
    const int k = int(J.size());
    Eigen::MatrixXd S(k, k);
    Eigen::VectorXd t(k);
    for (int p = 0; p < k; p++) {
      for (int q = 0; q < k; q++) S(p, q) = dot(extra_[J[p]], z_, column[J[q]]);
      S(p, p) += 1.0 / extra_[J[p]].w;
      t(p) = dot(extra_[J[p]], b, coord);
    }
    const Eigen::VectorXd sol = S.ldlt().solve(t);
    for (int q = 0; q < k; q++)
      for (int blk = 0; blk < B; blk++) b[blk].col(coord) -= sol(q) * z_[blk].col(column[J[q]]);
  }
}

// Many active terms: factorise A0 + terms (y alone, and x/z with the balance terms). The
// factors serve until the set of terms changes (a pair joins, or its closest points move).
void SpacetimeProblem::refactorWithExtras() {
  std::vector<Eigen::MatrixXd> unused(state_.blockSize.size());
  for (size_t k = 0; k < unused.size(); k++) unused[k].setZero(state_.blockSize[k], 3);
  BlockBandedMatrix Ay = constantMatrix();
  NormalEquations eq{&Ay, &unused};  // the right-hand side is not needed
  xzSeparate_ = false;
  for (const Extra& e : extra_) {
    if (e.mask == 7)
      eq.add(state_, e.coefs.data(), int(e.coefs.size()), e.w, nullptr);
    else
      xzSeparate_ = true;
  }
  if (!cy_.factorize(Ay)) throw std::runtime_error("the spacetime system is not positive definite");
  if (xzSeparate_) {
    for (const Extra& e : extra_)
      if (e.mask != 7) eq.add(state_, e.coefs.data(), int(e.coefs.size()), e.w, nullptr);
    if (!cxz_.factorize(Ay)) throw std::runtime_error("the spacetime system is not positive definite");
  }
  factoredKeys_ = extraKeys();
  factored_ = true;
}

std::vector<int64_t> SpacetimeProblem::extraKeys() const {
  std::vector<int64_t> keys;
  for (const Extra& e : extra_) keys.push_back(e.key);
  return keys;
}

void SpacetimeProblem::solveWithFactors(std::vector<Eigen::MatrixXd>& rhs) const {
  if (!xzSeparate_) {
    cy_.solveInPlace(rhs, solveScratch_);
    return;
  }
  const int B = int(rhs.size());
  std::vector<Eigen::MatrixXd> ry(B), rxz(B);
  for (int k = 0; k < B; k++) {
    ry[k] = rhs[k].col(1);
    rxz[k].resize(rhs[k].rows(), 2);
    rxz[k].col(0) = rhs[k].col(0);
    rxz[k].col(1) = rhs[k].col(2);
  }
  cy_.solveInPlace(ry, solveScratch_);
  cxz_.solveInPlace(rxz, solveScratch_);
  for (int k = 0; k < B; k++) {
    rhs[k].col(1) = ry[k].col(0);
    rhs[k].col(0) = rxz[k].col(0);
    rhs[k].col(2) = rxz[k].col(1);
  }
}

}  // namespace duet

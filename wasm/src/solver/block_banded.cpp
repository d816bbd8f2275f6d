// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/block_banded.h"

namespace duet {

void BlockBandedMatrix::resize(const std::vector<int>& sizes) {
  size = sizes;
  const int T = int(sizes.size());
  diag.resize(T);
  up1.resize(T);
  up2.resize(T);
  for (int t = 0; t < T; t++) {
    diag[t].setZero(sizes[t], sizes[t]);
    up1[t].setZero(sizes[t], t + 1 < T ? sizes[t + 1] : 0);
    up2[t].setZero(sizes[t], t + 2 < T ? sizes[t + 2] : 0);
  }
}

void BlockBandedMatrix::multiply(const std::vector<Eigen::MatrixXd>& x, std::vector<Eigen::MatrixXd>& y) const {
  const int T = blocks();
  y.resize(T);
  for (int t = 0; t < T; t++) {
    y[t].noalias() = diag[t] * x[t];
    if (t + 1 < T) y[t].noalias() += up1[t] * x[t + 1];
    if (t + 2 < T) y[t].noalias() += up2[t] * x[t + 2];
    if (t >= 1) y[t].noalias() += up1[t - 1].transpose() * x[t - 1];
    if (t >= 2) y[t].noalias() += up2[t - 2].transpose() * x[t - 2];
  }
}

bool BlockBandedCholesky::factorize(const BlockBandedMatrix& A) {
  const int T = A.blocks();
  Ldiag_.resize(T);
  L1_.resize(T);
  L2_.resize(T);
  Eigen::MatrixXd S, C;
  for (int t = 0; t < T; t++) {
    // S = A_tt - L_{t,t-1} L_{t,t-1}^T - L_{t,t-2} L_{t,t-2}^T; the factorisation reads S's lower
    // triangle only, so a rank update computes half of each product
    S = A.diag[t];
    if (t >= 1) S.selfadjointView<Eigen::Lower>().rankUpdate(L1_[t - 1], -1.0);
    if (t >= 2) S.selfadjointView<Eigen::Lower>().rankUpdate(L2_[t - 2], -1.0);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(S);  // in place: S's lower triangle becomes L_tt
    if (llt.info() != Eigen::Success) return false;
    Ldiag_[t].swap(S);  // its upper triangle is never read
    const auto Ltt = Ldiag_[t].triangularView<Eigen::Lower>();
    if (t + 1 < T) {
      Eigen::MatrixXd B = A.up1[t].transpose();
      if (t >= 1) B.noalias() -= L2_[t - 1] * L1_[t - 1].transpose();
      L1_[t] = Ltt.solve(B.transpose()).transpose();
    } else {
      L1_[t].resize(0, 0);
    }
    if (t + 2 < T) {
      L2_[t] = Ltt.solve(Eigen::MatrixXd(A.up2[t])).transpose();
    } else {
      L2_[t].resize(0, 0);
    }
  }
  return true;
}

size_t BlockBandedCholesky::bytes() const {
  size_t n = 0;
  for (size_t t = 0; t < Ldiag_.size(); t++) n += size_t(Ldiag_[t].size() + L1_[t].size() + L2_[t].size());
  return n * sizeof(double);
}

// Column by column: a solve has three right-hand sides (x, y, z), too few for Eigen's
// matrix-matrix kernels to pay for packing the factors on every call; matrix-vector products
// and triangular vector solves read the factors as they are.
void BlockBandedCholesky::solveInPlace(std::vector<Eigen::MatrixXd>& b) const {
  const int T = int(Ldiag_.size());
  const Eigen::Index cols = T ? b[0].cols() : 0;
  for (Eigen::Index c = 0; c < cols; c++) {
    // forward: L y = b
    for (int t = 0; t < T; t++) {
      auto bt = b[t].col(c);
      if (t >= 1) bt.noalias() -= L1_[t - 1] * b[t - 1].col(c);
      if (t >= 2) bt.noalias() -= L2_[t - 2] * b[t - 2].col(c);
      Ldiag_[t].triangularView<Eigen::Lower>().solveInPlace(bt);
    }
    // backward: L^T x = y
    for (int t = T - 1; t >= 0; t--) {
      auto bt = b[t].col(c);
      if (t + 1 < T) bt.noalias() -= L1_[t].transpose() * b[t + 1].col(c);
      if (t + 2 < T) bt.noalias() -= L2_[t].transpose() * b[t + 2].col(c);
      Ldiag_[t].triangularView<Eigen::Lower>().transpose().solveInPlace(bt);
    }
  }
}

}  // namespace duet

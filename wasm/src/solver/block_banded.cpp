// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/block_banded.h"

#include "solver/lower_triangular.h"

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

namespace {
// into s (the factorisation's member: this file keeps nothing of its own, block_banded.h)
void selectColumns(const Eigen::MatrixXd& U, ColumnSelection& s) {
  s.selects = false;
  s.zero = true;
  s.row.assign(size_t(U.cols()), -1);
  s.value.assign(size_t(U.cols()), 0.0);
  for (Eigen::Index j = 0; j < U.cols(); j++)
    for (Eigen::Index i = 0; i < U.rows(); i++) {
      if (U(i, j) == 0.0) continue;
      if (s.row[size_t(j)] >= 0) {  // a second nonzero in the column
        s = ColumnSelection();
        return;
      }
      s.row[size_t(j)] = int(i);
      s.value[size_t(j)] = U(i, j);
      s.zero = false;
    }
  s.selects = true;
}

// S -= U^T G U on S's lower triangle, G symmetric (its lower triangle is read)
void subtractSelectedGramian(const ColumnSelection& u, const Eigen::MatrixXd& G, Eigen::MatrixXd& S) {
  const Eigen::Index m = S.cols();
  for (Eigen::Index k = 0; k < m; k++) {
    const int rk = u.row[size_t(k)];
    if (rk < 0) continue;
    for (Eigen::Index j = k; j < m; j++) {
      const int rj = u.row[size_t(j)];
      if (rj < 0) continue;
      S(j, k) -= u.value[size_t(j)] * u.value[size_t(k)] * (rj >= rk ? G(rj, rk) : G(rk, rj));
    }
  }
}
}  // namespace

bool BlockBandedCholesky::factorize(const BlockBandedMatrix& A) {
  const int T = A.blocks();
  Minv_.resize(T);
  L1_.resize(T);
  L2_.resize(T);
  up2_.assign(T, ColumnSelection());
  Eigen::MatrixXd &S = S_, &P = P_;
  Eigen::MatrixXd* gram = gram_;  // M^T M of the blocks t - 2 and t - 1 (index t % 2)
  bool positive = true;
  for (int t = 0; t < T && positive; t++) {
    // S = A_tt - L_{t,t-1} L_{t,t-1}^T - L_{t,t-2} L_{t,t-2}^T; the factorisation reads S's lower
    // triangle only, so a rank update computes half of each product
    S = A.diag[t];
    if (t >= 1) S.selfadjointView<Eigen::Lower>().rankUpdate(L1_[t - 1], -1.0);
    if (t >= 2 && up2_[t - 2].selects) {
      if (!up2_[t - 2].zero) subtractSelectedGramian(up2_[t - 2], gram[t % 2], S);
    } else if (t >= 2) {
      S.selfadjointView<Eigen::Lower>().rankUpdate(L2_[t - 2], -1.0);
    }
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(S);  // in place: S's lower triangle becomes L_tt
    if (llt.info() != Eigen::Success) {
      positive = false;
      break;
    }
    Eigen::MatrixXd& M = Minv_[t];
    M.resize(A.size[t], A.size[t]);
    lowerTriangularInverse(S, M, inverseScratch_);
    if (t + 1 < T) {
      // B = A_{t+1,t} - L_{t+1,t-1} L_{t,t-1}^T, then L_{t+1,t} = B L_tt^-T
      Eigen::MatrixXd& B = L1_[t];
      B = A.up1[t].transpose();
      if (t >= 1 && up2_[t - 1].selects) {
        const ColumnSelection& u = up2_[t - 1];
        if (!u.zero) {
          P.noalias() = L1_[t - 1] * Minv_[t - 1].triangularView<Eigen::Lower>();
          for (Eigen::Index j = 0; j < B.rows(); j++)
            if (u.row[size_t(j)] >= 0) B.row(j) -= u.value[size_t(j)] * P.col(u.row[size_t(j)]).transpose();
        }
      } else if (t >= 1) {
        B.noalias() -= L2_[t - 1] * L1_[t - 1].transpose();
      }
      S.triangularView<Eigen::Lower>().transpose().solveInPlace<Eigen::OnTheRight>(B);
    } else {
      L1_[t].resize(0, 0);
    }
    L2_[t].resize(0, 0);
    if (t + 2 < T) {
      selectColumns(A.up2[t], up2_[t]);
      const ColumnSelection& u = up2_[t];
      if (!u.selects) {
        // L_{t+2,t} = U^T L_tt^-T
        L2_[t] = A.up2[t].transpose();
        S.triangularView<Eigen::Lower>().transpose().solveInPlace<Eigen::OnTheRight>(L2_[t]);
      } else if (!u.zero) {
        Eigen::MatrixXd& G = gram[t % 2];
        G.resize(A.size[t], A.size[t]);
        lowerGramian(M, G);
      }
    }
  }
  for (Eigen::MatrixXd* m : {&S_, &P_, &gram_[0], &gram_[1], &inverseScratch_}) m->resize(0, 0);
  return positive;
}

size_t BlockBandedCholesky::bytes() const {
  size_t n = 0;
  for (size_t t = 0; t < Minv_.size(); t++) {
    n += size_t(Minv_[t].size() + L1_[t].size() + L2_[t].size()) * sizeof(double);
    n += up2_[t].row.size() * (sizeof(int) + sizeof(double));
  }
  return n;
}

// Column by column: a solve has three right-hand sides (x, y, z), too few for Eigen's
// matrix-matrix kernels to pay for packing the factors on every call; matrix-vector products
// read the factors as they are.
//
// Forward, L y = b: y_t = M_t (b_t - L_{t,t-1} y_{t-1} - L_{t,t-2} y_{t-2}), with
// L_{t,t-2} y_{t-2} = U^T z_{t-2}, z = M^T y kept per block. Backward, L^T x = y:
// x_t = M_t^T (y_t - L_{t+1,t}^T x_{t+1} - M_t (U x_{t+2})).
//
// A column that is zero in its first blocks (the Woodbury columns of a capsule pair or a balance
// term: nonzero in its frames only) stays zero there in the forward pass: it starts at its first
// nonzero block.
void BlockBandedCholesky::solveInPlace(std::vector<Eigen::MatrixXd>& b, SolveScratch& scratch) const {
  const int T = int(Minv_.size());
  const Eigen::Index cols = T ? b[0].cols() : 0;
  std::vector<Eigen::VectorXd>& z = scratch.z;
  if (z.size() < size_t(T)) z.resize(size_t(T));
  Eigen::VectorXd& tmp = scratch.product;
  for (Eigen::Index c = 0; c < cols; c++) {
    int first = 0;
    while (first < T && b[first].col(c).isZero(0.0)) first++;
    for (int t = first; t < T; t++) {
      auto bt = b[t].col(c);
      if (t >= first + 1) bt.noalias() -= L1_[t - 1] * b[t - 1].col(c);
      if (t >= first + 2) {
        const ColumnSelection& u = up2_[t - 2];
        if (!u.selects) {
          bt.noalias() -= L2_[t - 2] * b[t - 2].col(c);
        } else if (!u.zero) {
          for (Eigen::Index j = 0; j < bt.size(); j++)
            if (u.row[size_t(j)] >= 0) bt[j] -= u.value[size_t(j)] * z[t - 2][u.row[size_t(j)]];
        }
      }
      tmp.noalias() = Minv_[t].triangularView<Eigen::Lower>() * bt;
      bt = tmp;
      if (t + 2 < T && up2_[t].selects && !up2_[t].zero)
        z[t].noalias() = Minv_[t].transpose().triangularView<Eigen::Upper>() * bt;
    }
    Eigen::VectorXd& s = scratch.selected;
    for (int t = T - 1; t >= 0; t--) {
      auto bt = b[t].col(c);
      if (t + 1 < T) bt.noalias() -= L1_[t].transpose() * b[t + 1].col(c);
      if (t + 2 < T) {
        const ColumnSelection& u = up2_[t];
        if (!u.selects) {
          bt.noalias() -= L2_[t].transpose() * b[t + 2].col(c);
        } else if (!u.zero) {
          s.setZero(bt.size());
          const auto x2 = b[t + 2].col(c);
          for (Eigen::Index j = 0; j < x2.size(); j++)
            if (u.row[size_t(j)] >= 0) s[u.row[size_t(j)]] += u.value[size_t(j)] * x2[j];
          bt.noalias() -= Minv_[t].triangularView<Eigen::Lower>() * s;
        }
      }
      tmp.noalias() = Minv_[t].transpose().triangularView<Eigen::Upper>() * bt;
      bt = tmp;
    }
  }
}

}  // namespace duet

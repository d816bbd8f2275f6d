// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/lower_triangular.h"

namespace duet {
namespace {
// Below this size the halves' products cost more in packing than they save in flops.
constexpr Eigen::Index kDirect = 16;

// X: at least (n - n / 2) x (n / 2); a level uses it after the levels below it are done
void inverseInto(const Eigen::Ref<const Eigen::MatrixXd>& L, Eigen::Ref<Eigen::MatrixXd> M,
                 Eigen::Ref<Eigen::MatrixXd> X) {
  const Eigen::Index n = L.rows();
  if (n <= kDirect) {
    // column j of M solves L m = e_j; its first j entries are zero
    for (Eigen::Index j = 0; j < n; j++) {
      M.col(j).head(j).setZero();
      M(j, j) = 1.0 / L(j, j);
      for (Eigen::Index i = j + 1; i < n; i++) {
        double s = 0;
        for (Eigen::Index k = j; k < i; k++) s += L(i, k) * M(k, j);
        M(i, j) = -s / L(i, i);
      }
    }
    return;
  }
  const Eigen::Index h = n / 2, r = n - h;
  inverseInto(L.topLeftCorner(h, h), M.topLeftCorner(h, h), X);
  inverseInto(L.bottomRightCorner(r, r), M.bottomRightCorner(r, r), X);
  M.topRightCorner(h, r).setZero();
  auto X21 = X.topLeftCorner(r, h);
  X21.noalias() = L.bottomLeftCorner(r, h) * M.topLeftCorner(h, h).triangularView<Eigen::Lower>();
  auto M21 = M.bottomLeftCorner(r, h);
  M21.noalias() = M.bottomRightCorner(r, r).triangularView<Eigen::Lower>() * X21;
  M21 = -M21;
}
}  // namespace

void lowerTriangularInverse(const Eigen::Ref<const Eigen::MatrixXd>& L, Eigen::Ref<Eigen::MatrixXd> M,
                            Eigen::MatrixXd& scratch) {
  const Eigen::Index n = L.rows();
  if (scratch.rows() < n - n / 2 || scratch.cols() < n / 2) scratch.resize(n - n / 2, n / 2);
  inverseInto(L, M, scratch);
}

void lowerGramian(const Eigen::Ref<const Eigen::MatrixXd>& M, Eigen::Ref<Eigen::MatrixXd> G) {
  const Eigen::Index n = M.rows();
  if (n <= kDirect) {
    // G_ij = sum over k >= i of M_ki M_kj  (i >= j: M_kj is zero above the diagonal)
    for (Eigen::Index j = 0; j < n; j++)
      for (Eigen::Index i = j; i < n; i++) G(i, j) = M.col(i).tail(n - i).dot(M.col(j).tail(n - i));
    return;
  }
  const Eigen::Index h = n / 2, r = n - h;
  const auto M21 = M.bottomLeftCorner(r, h);
  lowerGramian(M.topLeftCorner(h, h), G.topLeftCorner(h, h));
  G.topLeftCorner(h, h).selfadjointView<Eigen::Lower>().rankUpdate(M21.transpose(), 1.0);
  G.bottomLeftCorner(r, h).noalias() = M.bottomRightCorner(r, r).triangularView<Eigen::Lower>().transpose() * M21;
  lowerGramian(M.bottomRightCorner(r, r), G.bottomRightCorner(r, r));
}

}  // namespace duet

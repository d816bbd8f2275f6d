// Duet solver - symmetric positive definite block-banded matrices (bandwidth two blocks) and
// their Cholesky factorization.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A spacetime problem's normal matrix couples a frame with itself (Laplacian, bones, capsules),
// and through the acceleration term with the frames one and two steps away; its blocks are
// nearly dense (the Laplacian couples two-ring mesh neighbours). Dense blocks in a band are
// the matrix's real shape, so a block Cholesky A = L L^T with dense Eigen blocks beats a
// general sparse factorization here. Block t has size n_t (the frame's free vertices); the
// same matrix serves x, y and z, and solves take three right-hand-side columns at once.
//
// The blocks two frames apart come from the acceleration term alone, which couples a vertex
// with itself: A_{t,t+2} has at most one nonzero per column, U = sum_j u_j e_{r_j} e_j^T. Then
// L_{t+2,t} = U^T L_tt^-T holds scaled columns of M = L_tt^-1, L_{t+2,t} L_{t+2,t}^T = U^T (M^T M) U
// and L_{t+2,t} L_{t+1,t}^T = U^T (L_{t+1,t} M)^T, which lower_triangular.h computes in a third of
// the flops of the dense products (a block without that shape takes the dense ones).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

namespace duet {

struct BlockBandedMatrix {
  std::vector<int> size;              // n_t per block
  std::vector<Eigen::MatrixXd> diag;  // A_tt
  std::vector<Eigen::MatrixXd> up1;   // A_{t,t+1}  (n_t x n_{t+1})
  std::vector<Eigen::MatrixXd> up2;   // A_{t,t+2}

  void resize(const std::vector<int>& sizes);
  int blocks() const { return int(size.size()); }
  // y = A x for stacked block vectors (rows = sum n_t, any number of columns).
  void multiply(const std::vector<Eigen::MatrixXd>& x, std::vector<Eigen::MatrixXd>& y) const;
};

class BlockBandedCholesky {
 public:
  // Returns false when A is not positive definite.
  bool factorize(const BlockBandedMatrix& A);
  // Solves A x = b in place (b: one matrix per block, n_t rows, k columns).
  void solveInPlace(std::vector<Eigen::MatrixXd>& b) const;
  size_t bytes() const;  // of the factors' blocks

 private:
  std::vector<Eigen::MatrixXd> Ldiag_;  // lower-triangular factors of the diagonal blocks
  std::vector<Eigen::MatrixXd> L1_;     // L_{t+1,t}
  std::vector<Eigen::MatrixXd> L2_;     // L_{t+2,t}
};

}  // namespace duet

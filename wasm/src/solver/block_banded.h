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
//
// The factors kept are M_t = L_tt^-1, L_{t+1,t} and, for a selecting band, U alone: a solve's
// triangular steps are then products with M (no division, no chain from row to row), and
// L_{t+2,t} y = U^T (M^T y) and L_{t+2,t}^T x = M (U x) are triangular products of half the flops
// of a dense L_{t+2,t}'s, which is not stored (a third fewer bytes: more systems in a cache).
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

// U = A_{t,t+2} = sum_j value_j e_{row_j} e_j^T (row_j -1: column j is zero), or not that shape
struct ColumnSelection {
  bool selects = false;
  bool zero = true;
  std::vector<int> row;
  std::vector<double> value;
};

// A solve's working vectors, kept by its caller from solve to solve (a factorisation may serve
// several callers at once, so they are not the factorisation's).
struct SolveScratch {
  std::vector<Eigen::VectorXd> z;
  Eigen::VectorXd product, selected;
};

// block_banded.cpp is built without exception handling in WASM (wasm/CMakeLists.txt): its
// functions throw nothing, and what they allocate belongs to the matrices or the caller's scratch,
// so a bad_alloc passing through them leaves nothing of theirs to free (but Eigen's own buffers
// for products of blocks over about 120 x 120, which are on the heap and would be lost then).
class BlockBandedCholesky {
 public:
  // Returns false when A is not positive definite.
  bool factorize(const BlockBandedMatrix& A);
  // Solves A x = b in place (b: one matrix per block, n_t rows, k columns).
  void solveInPlace(std::vector<Eigen::MatrixXd>& b, SolveScratch& scratch) const;
  void solveInPlace(std::vector<Eigen::MatrixXd>& b) const {
    SolveScratch scratch;
    solveInPlace(b, scratch);
  }
  size_t bytes() const;  // of the factors' blocks

 private:
  // factorize's working matrices, released when it returns
  Eigen::MatrixXd S_, P_, gram_[2], inverseScratch_;
  std::vector<Eigen::MatrixXd> Minv_;  // M_t = L_tt^-1 (lower triangular; the upper part zero)
  std::vector<Eigen::MatrixXd> L1_;    // L_{t+1,t}
  std::vector<ColumnSelection> up2_;   // A_{t,t+2} when it selects (then L2_[t] is empty)
  std::vector<Eigen::MatrixXd> L2_;    // L_{t+2,t} of a band that does not select
};

}  // namespace duet

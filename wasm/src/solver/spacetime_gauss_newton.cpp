// Duet solver - the Gauss-Newton global step of a spacetime problem.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Gauss-Newton linearises a bone (and a contact, and an active capsule pair) along its current
// direction n: w (n . d - l)^2 with d = x_a - x_b, where local-global uses w |d - l n|^2. The two
// differ by exactly w |P d|^2, P = I - n n^T, whose gradient vanishes at d = l n. So the
// Gauss-Newton normal matrix is the local-global one applied to x, y and z alike, plus the
// capsule and balance terms, minus w J^T P J for every such term (the terms hand these over as
// Directional entries, terms/term.h); the right-hand side is the local-global one plus w J^T P s
// for the share s of the term's fixed vertices. The matrix couples x, y and z of a vertex
// (blocks of 3n per frame) and changes every iteration, so it is factorised every iteration:
// this is what the paper's SP pays per iteration.
#include "solver/spacetime_problem.h"

namespace duet {
namespace {

// A(i, j) += v where the symmetric band stores blocks (ba, bb) with bb in ba..ba+2; entries
// below the band's diagonal blocks are the transposes of ones added in the other order.
inline void addBandEntry(BlockBandedMatrix& A, int ba, int i, int bb, int j, double v) {
  if (bb == ba)
    A.diag[ba](i, j) += v;
  else if (bb == ba + 1)
    A.up1[ba](i, j) += v;
  else if (bb == ba + 2)
    A.up2[ba](i, j) += v;
}

// D = S (x) I_3 on interleaved coordinates (row 3 i + c is coordinate c of variable i).
void expandToCoordinates(const Eigen::MatrixXd& S, Eigen::MatrixXd& D) {
  D.setZero(3 * S.rows(), 3 * S.cols());
  for (Eigen::Index j = 0; j < S.cols(); j++)
    for (Eigen::Index i = 0; i < S.rows(); i++) {
      const double v = S(i, j);
      if (v == 0.0) continue;
      for (int c = 0; c < 3; c++) D(3 * i + c, 3 * j + c) = v;
    }
}

}  // namespace

void assembleGaussNewton(const ProblemState& s, const BlockBandedMatrix& A0, const std::vector<Eigen::MatrixXd>& rhs,
                         const std::vector<Extra>& extra, const std::vector<Directional>& directional,
                         BlockBandedMatrix& G, std::vector<Eigen::MatrixXd>& r) {
  const int B = s.blocks();
  G.size.resize(B);
  G.diag.resize(B);
  G.up1.resize(B);
  G.up2.resize(B);
  r.resize(B);
  for (int b = 0; b < B; b++) {
    G.size[b] = 3 * s.blockSize[b];
    expandToCoordinates(A0.diag[b], G.diag[b]);
    expandToCoordinates(A0.up1[b], G.up1[b]);
    expandToCoordinates(A0.up2[b], G.up2[b]);
    r[b].resize(3 * s.blockSize[b], 1);
    for (int i = 0; i < s.blockSize[b]; i++)
      for (int c = 0; c < 3; c++) r[b](3 * i + c, 0) = rhs[b](i, c);
  }
  // capsule and balance terms: their right-hand sides are in rhs already
  for (const Extra& e : extra) {
    for (const Coef& p : e.coefs) {
      const int i = s.var(p.node, p.vertex);
      if (i < 0) continue;
      for (const Coef& q : e.coefs) {
        const int j = s.var(q.node, q.vertex);
        if (j < 0) continue;
        for (int c = 0; c < 3; c++)
          if (e.mask & (1 << c))
            addBandEntry(G, s.nodeBlock[p.node], 3 * i + c, s.nodeBlock[q.node], 3 * j + c, e.w * p.c * q.c);
      }
    }
  }
  // minus the perpendicular part w |P (sum c x)|^2 of every direction-linearised term
  for (const Directional& d : directional) {
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d.n * d.n.transpose();
    Eigen::Vector3d fixedSum(0, 0, 0);
    for (int a = 0; a < d.count; a++)
      if (s.var(d.coefs[a].node, d.coefs[a].vertex) < 0)
        fixedSum += d.coefs[a].c * s.at(d.coefs[a].node, d.coefs[a].vertex);
    const Eigen::Vector3d Ps = P * fixedSum;
    for (int a = 0; a < d.count; a++) {
      const Coef& p = d.coefs[a];
      const int i = s.var(p.node, p.vertex);
      if (i < 0) continue;
      const int ba = s.nodeBlock[p.node];
      r[ba].block<3, 1>(3 * i, 0) += d.w * p.c * Ps;
      for (int b = 0; b < d.count; b++) {
        const Coef& q = d.coefs[b];
        const int j = s.var(q.node, q.vertex);
        if (j < 0) continue;
        const int bb = s.nodeBlock[q.node];
        for (int c = 0; c < 3; c++)
          for (int e = 0; e < 3; e++) addBandEntry(G, ba, 3 * i + c, bb, 3 * j + e, -d.w * p.c * q.c * P(c, e));
      }
    }
  }
}

// rhs: the local-global right-hand side (n x 3 per block); on success, the solved positions of
// the free vertices in the same layout. Returns false (rhs untouched) if the system is not
// positive definite, so the caller can take the local-global step instead.
bool SpacetimeProblem::solveGaussNewton(std::vector<Eigen::MatrixXd>& rhs) {
  std::vector<Eigen::MatrixXd> r;
  assembleGaussNewton(state_, constantMatrix(), rhs, extra_, directional_, gnMatrix_, r);
  if (!gnFactors_.factorize(gnMatrix_)) return false;
  gnFactors_.solveInPlace(r, solveScratch_);
  for (int b = 0; b < state_.blocks(); b++)
    for (int i = 0; i < state_.blockSize[b]; i++)
      for (int c = 0; c < 3; c++) rhs[b](i, c) = r[b](3 * i + c, 0);
  return true;
}

// A full Gauss-Newton step can overshoot: the linearised bone lets a bone turn freely, and a
// turned bone ends up longer. Halve the step (x: the step's end, n x 3 per block) until the
// objective, with this iteration's Laplacian targets, does not grow.
void SpacetimeProblem::backtrackGaussNewtonStep(std::vector<Eigen::MatrixXd>& x) {
  const int B = state_.blocks();
  const std::vector<Eigen::MatrixXd> x0 = state_.freePositions();
  std::vector<Eigen::MatrixXd> trial(B);
  auto place = [&](double alpha) {
    for (int b = 0; b < B; b++) trial[b] = x0[b] + alpha * (x[b] - x0[b]);
    state_.setFreePositions(trial);
  };
  const double e0 = objective();
  double alpha = 1.0;
  for (int k = 0; k < 6; k++, alpha *= 0.5) {
    place(alpha);
    if (objective() <= e0) break;
  }
  for (int b = 0; b < B; b++) x[b] = x0[b] + alpha * (x[b] - x0[b]);
}

}  // namespace duet

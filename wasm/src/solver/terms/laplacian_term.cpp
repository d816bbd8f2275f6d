// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/terms/laplacian_term.h"

#include <algorithm>
#include <cmath>

namespace duet {
namespace {

// Solves H x = b for a symmetric 3 x 3 H (its lower triangle read) by its adjugate: one division,
// where a Cholesky factorisation chains three square roots and six divisions (a rotation fit runs
// about 70,000 times a solve and its time is that chain's latency). False when H is not positive
// definite (Sylvester: its leading minors H00, H00 H11 - H10^2 and det H positive).
inline bool solveSymmetric3(const Eigen::Matrix3d& H, const Eigen::Vector3d& b, Eigen::Vector3d& x) {
  const double h00 = H(0, 0), h10 = H(1, 0), h20 = H(2, 0), h11 = H(1, 1), h21 = H(2, 1), h22 = H(2, 2);
  const double a00 = h11 * h22 - h21 * h21, a01 = h20 * h21 - h10 * h22, a02 = h10 * h21 - h11 * h20;
  const double a11 = h00 * h22 - h20 * h20, a12 = h10 * h20 - h00 * h21, a22 = h00 * h11 - h10 * h10;
  const double det = h00 * a00 + h10 * a01 + h20 * a02;
  if (!(h00 > 0 && a22 > 0 && det > 0)) return false;
  const double inv = 1.0 / det;
  x.x() = (a00 * b.x() + a01 * b.y() + a02 * b.z()) * inv;
  x.y() = (a01 * b.x() + a11 * b.y() + a12 * b.z()) * inv;
  x.z() = (a02 * b.x() + a12 * b.y() + a22 * b.z()) * inv;
  return true;
}

// A row's residual L_i x - delta' = (x_i - delta') - sum_k w_k x_k, one expression for the
// energy and the local step's by-product of it (the same value to the bit).
inline Eigen::Vector3d rowResidual(const Eigen::Vector3d& x, const Eigen::Vector3d& target,
                                   const Eigen::Vector3d& neighbours) {
  return (x - target) - neighbours;
}

}  // namespace

// Newton steps on R <- exp([w]) R: with M = R A^T the gradient is omega = sum_i R_i x A_i
// (columns) and the Hessian sym(M) - tr(M) I, so w = (tr(M) I - sym(M))^-1 omega. Mueller et al.
// 2016 take the scalar tr(M) for the matrix: that converges linearly (11 of 12 allowed steps on
// average here), Newton in two or three.
//
// The loop ends on a step under kStop (not applied). A Newton step under kFinal ends it once
// applied: the next is then under 1e-12 rad on every input measured (BENCHMARKS.md, "Rotation
// fits"), so the evaluation that would only find it under kStop is skipped and q is the same to
// the bit: 1.58 evaluations a fit on 22_17 (was 2.18), 1.71 on the 60 s take (was 2.23).
void fitRotation(const Eigen::Matrix3d& A, Eigen::Quaterniond& q) {
  constexpr double kStop = 1e-7, kFinal = 1e-4;
  for (int it = 0; it < 12; it++) {
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Eigen::Vector3d omega = R.col(0).cross(A.col(0)) + R.col(1).cross(A.col(1)) + R.col(2).cross(A.col(2));
    const Eigen::Matrix3d M = R * A.transpose();
    const double tr = M.trace();
    const Eigen::Matrix3d H = tr * Eigen::Matrix3d::Identity() - 0.5 * (M + M.transpose());
    // far from the maximum H need not be positive definite: a scaled gradient step there
    Eigen::Vector3d w;
    const bool newton = solveSymmetric3(H, omega, w);
    if (!newton) w = omega / (std::abs(tr) + 1e-12);
    const double step = w.norm();
    if (step < kStop) break;
    // first-order rotation step (no trigonometry): the fixed point, omega = 0, is the same
    q = Eigen::Quaterniond(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()) * q;
    q.normalize();
    if (newton && step < kFinal) break;
  }
}

LaplacianTerm::LaplacianTerm(const Settings& st, Rows rows)
    : WeightedTerm(st.weights.laplacian * (rows == GroundPoints ? st.weights.ground : 1.0)),
      rows_(rows),
      rotates_(rows == SceneVertices && st.rotationInvariant) {}

// The rows' share of the normal equations, as NormalEquations::add sums them, with each row's
// unknowns read from its block's table: a row has about 13 coefficients (the vertex with 1, its
// neighbours with -weight), all in its own frame's block.
void LaplacianTerm::addConstant(const ProblemState& s, NormalEquations& eq) const {
  std::vector<int> unknown;  // a row's free coefficients: their unknowns
  std::vector<double> coef;  // and coefficients
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    const LaplacianOperator& L = s.laplacian(b);
    const int* variable = &s.variable[size_t(t) * s.M];
    for (int r = first(s); r < last(s); r++) {
      const int begin = L.start[r], end = L.start[r + 1];
      if (unknown.size() < size_t(end - begin + 1)) {
        unknown.resize(end - begin + 1);
        coef.resize(end - begin + 1);
      }
      double fixedSum[3] = {0, 0, 0};
      int n = 0;
      for (int e = begin - 1; e < end; e++) {
        const int v = e < begin ? r : L.neighbour[e];
        const double c = e < begin ? 1.0 : -L.weight[e];
        const int i = variable[v];
        if (i >= 0) {
          unknown[n] = i;
          coef[n++] = c;
          continue;
        }
        const double* p = s.pos(t, v);
        for (int k = 0; k < 3; k++) fixedSum[k] += c * p[k];
      }
      const double residual[3] = {0.0 - fixedSum[0], 0.0 - fixedSum[1], 0.0 - fixedSum[2]};
      eq.addWithinBlock(b, unknown.data(), coef.data(), n, w_, residual, 7);
    }
  }
}

void LaplacianTerm::localStep(const ProblemState& s, LocalStep& step) {
  const Preprocessed& pre = *s.ctx.pre;
  const Targets& tg = *s.ctx.targets;
  const int B = s.blocks(), M = s.M, V = s.V;
  target_.resize(size_t(B) * M);
  if (rotates_ && rotation_.empty()) rotation_.assign(size_t(B) * M, Eigen::Quaterniond::Identity());
  const bool restKnown = restMu_ == step.mu && restTarget_.size() == size_t(B) * M;
  restTarget_.resize(size_t(B) * M);
  restMu_ = step.mu;
  refMesh_.resize(size_t(M) * 3);
  double rowsEnergy = 0;  // energy(s) at these positions and targets, summed in its order
  for (int b = 0; b < B; b++) {
    const int t = s.blockNode[b];
    const int f = s.frameOf(t);
    std::copy_n(s.reference(f, 0), V * 3, refMesh_.begin());
    std::copy_n(pre.groundAt(f), pre.groundCount * 3, refMesh_.begin() + V * 3);
    const double* ref = refMesh_.data();
    const LaplacianOperator& L = s.laplacian(b);
    // NormalEquations::scatter with this block's unknowns and right-hand side looked up once, and
    // the flags and arrays read into locals: the stores into rhs would otherwise reload them
    const int* variable = &s.variable[size_t(t) * M];
    Eigen::MatrixXd& rhs = (*step.eq.rhs)[b];
    double* const rhsData = rhs.data();
    const Eigen::Index ld = rhs.rows();
    const int* const start = L.start.data();
    const int* const neighbour = L.neighbour.data();
    const double* const weight = L.weight.data();
    const double* const x = s.pos(t, 0);
    const bool rotates = rotates_;
    const double w = w_;
    auto scatterRow = [&](int vertex, double wc, const Eigen::Vector3d& d) {
      const int i = variable[vertex];
      if (i < 0) return;
      rhsData[i] += wc * d.x();
      rhsData[i + ld] += wc * d.y();
      rhsData[i + 2 * ld] += wc * d.z();
    };
    for (int r = first(s); r < last(s); r++) {
      Eigen::Vector3d& rest = restTarget_[size_t(b) * M + r];
      if (!restKnown) rest.setZero();
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      Eigen::Vector3d neighbours = Eigen::Vector3d::Zero();  // sum_k w_k x_k, for the energy
      const Eigen::Vector3d pr(x[3 * r], x[3 * r + 1], x[3 * r + 2]);
      auto edge = [&](int e) {
        const int q = neighbour[e];
        return Eigen::Vector3d(ref[3 * r] - ref[3 * q], ref[3 * r + 1] - ref[3 * q + 1],
                               ref[3 * r + 2] - ref[3 * q + 2]);
      };
      auto addNeighbour = [&](int e) {
        const double* pq = x + 3 * neighbour[e];
        neighbours += weight[e] * Eigen::Vector3d(pq[0], pq[1], pq[2]);
      };
      auto addCovariance = [&](int e, const Eigen::Vector3d& refEdge) {
        const double* pq = x + 3 * neighbour[e];
        cov.noalias() += (weight[e] * (pr - Eigen::Vector3d(pq[0], pq[1], pq[2]))) * refEdge.transpose();
      };
      if (restKnown && rotates) {  // every iteration of a problem but its first
        for (int e = start[r]; e < start[r + 1]; e++) {
          addCovariance(e, edge(e));
          addNeighbour(e);
        }
      } else if (!restKnown) {
        for (int e = start[r]; e < start[r + 1]; e++) {
          const Eigen::Vector3d refEdge = edge(e);
          rest += (step.morphed(edgeScale(tg, r, neighbour[e], V)) * weight[e]) * refEdge;
          if (rotates) addCovariance(e, refEdge);
          addNeighbour(e);
        }
      } else {
        for (int e = start[r]; e < start[r + 1]; e++) addNeighbour(e);
      }
      Eigen::Vector3d dv = rest;
      if (rotates) {
        Eigen::Quaterniond& q = rotation_[size_t(b) * M + r];
        fitRotation(cov, q);
        dv = q * dv;
      }
      target_[size_t(b) * M + r] = dv;
      rowsEnergy += w * rowResidual(pr, dv, neighbours).squaredNorm();
      scatterRow(r, w, dv);
      for (int e = start[r]; e < start[r + 1]; e++) scatterRow(neighbour[e], -w * weight[e], dv);
    }
  }
  step.energyHere = rowsEnergy;
}

double LaplacianTerm::energy(const ProblemState& s) const {
  double e = 0;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    const LaplacianOperator& L = s.laplacian(b);
    for (int r = first(s); r < last(s); r++) {
      Eigen::Vector3d neighbours = Eigen::Vector3d::Zero();
      for (int k = L.start[r]; k < L.start[r + 1]; k++) neighbours += L.weight[k] * s.at(t, L.neighbour[k]);
      e += w_ * rowResidual(s.at(t, r), target_[size_t(b) * s.M + r], neighbours).squaredNorm();
    }
  }
  return e;
}

}  // namespace duet

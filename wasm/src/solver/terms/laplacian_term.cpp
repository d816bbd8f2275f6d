// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/terms/laplacian_term.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace duet {
namespace {

// Four fits side by side, lane l holding one fit: the arithmetic of each is written once, for
// Eigen's packets (two doubles on SSE2 and WASM SIMD), and a fit is a chain of dependent divisions
// and square roots, so four chains in flight fill the time one waits on its own.
using Lanes = Eigen::Array4d;

// c ? a : b, lane by lane and by the bits (no branch on an outcome that varies from fit to fit)
inline Lanes choose(const Lanes& c, const Lanes& a, const Lanes& b) {
  Lanes r;
  for (int l = 0; l < 4; l++) {
    uint64_t ua, ub, uc;
    std::memcpy(&ua, &a[l], 8);
    std::memcpy(&ub, &b[l], 8);
    std::memcpy(&uc, &c[l], 8);
    const uint64_t u = (ua & uc) | (ub & ~uc);
    std::memcpy(&r[l], &u, 8);
  }
  return r;
}

// all bits set where a lane's condition holds (a select mask for choose)
inline Lanes laneMask(const Eigen::Array<bool, 4, 1>& c) {
  Lanes m;
  for (int l = 0; l < 4; l++) {
    const uint64_t u = uint64_t(0) - uint64_t(c[l]);
    std::memcpy(&m[l], &u, 8);
  }
  return m;
}

// One Newton step of four fits on R <- exp([w]) R: with M = R A^T the gradient is
// omega = sum_i R_i x A_i (columns) and the Hessian sym(M) - tr(M) I, so
// w = (tr(M) I - sym(M))^-1 omega, solved by the adjugate (one division; H's leading minors
// H00, H00 H11 - H10^2 and det H positive say it is positive definite, Sylvester). Mueller et al.
// 2016 take the scalar tr(M) for the matrix: that converges linearly (11 of 12 allowed steps on
// average here), Newton in two or three. Far from the maximum H need not be positive definite: a
// scaled gradient step there. Each sum is ordered as Eigen orders the same Matrix3d, Vector3d and
// Quaterniond expressions (its SSE2 quaternion product and 4-vector norm among them), so a fit
// gives the rotation of those expressions to the bit (checked on the solver's inputs).
//
// A fit ends on a step under kStop (not applied). A Newton step under kFinal ends it once
// applied: the next is then under 1e-12 rad on every input measured (BENCHMARKS.md, "Rotation
// fits"): 1.58 evaluations a fit on 22_17, 1.71 on the 60 s take. a[3 * i + j] = A(i, j); q is
// x, y, z, w; done is set in the lanes whose fit ends.
inline void rotationSteps(const Lanes (&a)[9], Lanes (&q)[4], bool (&done)[4]) {
  constexpr double kStop = 1e-7, kFinal = 1e-4;
  const Lanes &qx = q[0], &qy = q[1], &qz = q[2], &qw = q[3];
  const Lanes tx = 2.0 * qx, ty = 2.0 * qy, tz = 2.0 * qz;
  const Lanes twx = tx * qw, twy = ty * qw, twz = tz * qw, txx = tx * qx, txy = ty * qx, txz = tz * qx;
  const Lanes tyy = ty * qy, tyz = tz * qy, tzz = tz * qz;
  const Lanes R[9] = {1.0 - (tyy + tzz), txy - twz,         txz + twy,  //
                      txy + twz,         1.0 - (txx + tzz), tyz - twx,  //
                      txz - twy,         tyz + twx,         1.0 - (txx + tyy)};
  auto r = [&](int i, int j) -> const Lanes& { return R[3 * i + j]; };
  auto A = [&](int i, int j) -> const Lanes& { return a[3 * i + j]; };
  // omega = sum_c R.col(c) x A.col(c)
  Lanes omega[3];
  for (int k = 0; k < 3; k++) {
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    auto cross = [&](int c) { return r(k1, c) * A(k2, c) - r(k2, c) * A(k1, c); };
    omega[k] = (cross(0) + cross(1)) + cross(2);
  }
  // M = R A^T. Eigen sums a 3 x 3 product's first two rows as packets, left to right, and its
  // third row and a trace as a tree, the last two terms first
  Lanes M[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      const Lanes p0 = r(i, 0) * A(j, 0), p1 = r(i, 1) * A(j, 1), p2 = r(i, 2) * A(j, 2);
      M[3 * i + j] = i < 2 ? Lanes((p0 + p1) + p2) : Lanes(p0 + (p1 + p2));
    }
  const Lanes tr = M[0] + (M[4] + M[8]);
  auto h = [&](int i, int j) { return tr * (i == j ? 1.0 : 0.0) - 0.5 * (M[3 * i + j] + M[3 * j + i]); };
  const Lanes h00 = h(0, 0), h10 = h(1, 0), h20 = h(2, 0), h11 = h(1, 1), h21 = h(2, 1), h22 = h(2, 2);
  const Lanes a00 = h11 * h22 - h21 * h21, a01 = h20 * h21 - h10 * h22, a02 = h10 * h21 - h11 * h20;
  const Lanes a11 = h00 * h22 - h20 * h20, a12 = h10 * h20 - h00 * h21, a22 = h00 * h11 - h10 * h10;
  const Lanes det = (h00 * a00 + h10 * a01) + h20 * a02;
  const Lanes inv = 1.0 / det;
  const Eigen::Array<bool, 4, 1> isNewton = (h00 > 0.0) && (a22 > 0.0) && (det > 0.0);
  const Lanes newton = laneMask(isNewton);
  const Lanes gradientScale = tr.abs() + 1e-12;
  const Lanes w[3] = {
      choose(newton, ((a00 * omega[0] + a01 * omega[1]) + a02 * omega[2]) * inv, omega[0] / gradientScale),
      choose(newton, ((a01 * omega[0] + a11 * omega[1]) + a12 * omega[2]) * inv, omega[1] / gradientScale),
      choose(newton, ((a02 * omega[0] + a12 * omega[1]) + a22 * omega[2]) * inv, omega[2] / gradientScale)};
  const Lanes step = ((w[0] * w[0] + w[1] * w[1]) + w[2] * w[2]).sqrt();
  // first-order rotation step (no trigonometry), (1, w / 2) q: the fixed point, omega = 0, is the same
  const Lanes sx = 0.5 * w[0], sy = 0.5 * w[1], sz = 0.5 * w[2];
  Lanes next[4] = {(qx + sy * qz) - (sz * qy - sx * qw), (qy + sy * qw) + (sz * qx - sx * qz),
                   (qz - sy * qx) + (sz * qw + sx * qy), (qw - sy * qy) - (sz * qz + sx * qx)};
  const Lanes norm2 = (next[0] * next[0] + next[2] * next[2]) + (next[1] * next[1] + next[3] * next[3]);
  const Lanes norm = norm2.sqrt();
  const Eigen::Array<bool, 4, 1> stops = step < kStop;
  const Lanes apply = laneMask(!stops);
  for (int k = 0; k < 4; k++) q[k] = choose(apply, next[k] / norm, q[k]);
  const Eigen::Array<bool, 4, 1> ends = stops || (isNewton && step < kFinal);
  for (int l = 0; l < 4; l++) done[l] = ends[l];
}

// A row's residual L_i x - delta' = (x_i - delta') - sum_k w_k x_k, one expression for the
// energy and the local step's by-product of it (the same value to the bit).
inline Eigen::Vector3d rowResidual(const Eigen::Vector3d& x, const Eigen::Vector3d& target,
                                   const Eigen::Vector3d& neighbours) {
  return (x - target) - neighbours;
}

}  // namespace

// The fits four at a time, a step of every unfinished one per pass, the finished ones dropped
// from the list between passes (each fit takes the same steps as alone).
void fitRotations(const Eigen::Matrix3d* A, Eigen::Quaterniond* q, int n, std::vector<int>& active) {
  active.resize(size_t(n));
  for (int j = 0; j < n; j++) active[size_t(j)] = j;
  for (int it = 0; it < 12 && n > 0; it++) {
    int kept = 0;
    for (int k = 0; k < n; k += 4) {
      const int lanes = std::min(4, n - k);
      int row[4];
      for (int l = 0; l < 4; l++) row[l] = active[size_t(k + std::min(l, lanes - 1))];  // spare lanes repeat
      Lanes a[9], qs[4];
      for (int l = 0; l < 4; l++) {
        const Eigen::Matrix3d& Al = A[row[l]];
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++) a[3 * i + j][l] = Al(i, j);
        for (int c = 0; c < 4; c++) qs[c][l] = q[row[l]].coeffs()[c];
      }
      bool done[4];
      rotationSteps(a, qs, done);
      for (int l = 0; l < lanes; l++) {
        for (int c = 0; c < 4; c++) q[row[l]].coeffs()[c] = qs[c][l];
        active[size_t(kept)] = row[l];
        kept += int(!done[l]);
      }
    }
    n = kept;
  }
}

void fitRotation(const Eigen::Matrix3d& A, Eigen::Quaterniond& q) {
  std::vector<int> active;
  fitRotations(&A, &q, 1, active);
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
    // the rows' covariances first, then their rotation fits together (fitRotations), then the
    // rotated targets into the right-hand side
    const int r0 = first(s), rows = last(s) - r0;
    cov_.resize(size_t(rows));
    neighbourSum_.resize(size_t(rows));
    for (int r = r0; r < r0 + rows; r++) {
      Eigen::Vector3d& rest = restTarget_[size_t(b) * M + r];
      if (!restKnown) rest.setZero();
      // summed in registers, stored once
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
      cov_[size_t(r - r0)] = cov;
      neighbourSum_[size_t(r - r0)] = neighbours;
    }
    if (rotates) fitRotations(cov_.data(), &rotation_[size_t(b) * M + r0], rows, fitting_);
    for (int r = r0; r < r0 + rows; r++) {
      Eigen::Vector3d dv = restTarget_[size_t(b) * M + r];
      if (rotates) dv = rotation_[size_t(b) * M + r] * dv;
      target_[size_t(b) * M + r] = dv;
      const Eigen::Vector3d pr(x[3 * r], x[3 * r + 1], x[3 * r + 2]);
      rowsEnergy += w * rowResidual(pr, dv, neighbourSum_[size_t(r - r0)]).squaredNorm();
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

// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/spacetime_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "geometry/support_polygon.h"
#include "solver/anderson.h"
#include "solver/capsules.h"
#include "solver/residuals.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace duet {
namespace {

constexpr double kTikhonov = 1e-9;
constexpr int kMaxWoodburyTerms = 48;  // more active terms than this: refactorise instead
constexpr double kFootHalfWidth = 0.04;   // metres: support area around a planted contact
#ifdef __EMSCRIPTEN__
constexpr double kMaxGaussNewtonBytes = 320.0 * (1 << 20);  // fits the module's fixed 512 MiB beside a scene
#else
constexpr double kMaxGaussNewtonBytes = 2048.0 * (1 << 20);
#endif

inline Eigen::Vector3d vec(const double* p) { return {p[0], p[1], p[2]}; }

// The rotation R maximising tr(R^T A), i.e. the one that best maps the reference edges onto the
// current ones (A = sum w cur ref^T), warm-started from q. Newton steps on R <- exp([w]) R:
// with M = R A^T the gradient is omega = sum_i R_i x A_i (columns) and the Hessian
// sym(M) - tr(M) I, so w = (tr(M) I - sym(M))^-1 omega. Mueller et al. 2016 take the scalar
// tr(M) for the matrix: that converges linearly (11 of 12 allowed steps on average here),
// Newton in two or three.
void fitRotation(const Eigen::Matrix3d& A, Eigen::Quaterniond& q) {
  for (int it = 0; it < 12; it++) {
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Eigen::Vector3d omega = R.col(0).cross(A.col(0)) + R.col(1).cross(A.col(1)) + R.col(2).cross(A.col(2));
    const Eigen::Matrix3d M = R * A.transpose();
    const double tr = M.trace();
    const Eigen::Matrix3d H = tr * Eigen::Matrix3d::Identity() - 0.5 * (M + M.transpose());
    const Eigen::LLT<Eigen::Matrix3d> llt(H);
    // far from the maximum H need not be positive definite: a scaled gradient step there
    const Eigen::Vector3d w = llt.info() == Eigen::Success ? Eigen::Vector3d(llt.solve(omega)) : Eigen::Vector3d(omega / (std::abs(tr) + 1e-12));
    if (w.norm() < 1e-7) break;
    // first-order rotation step (no trigonometry): the fixed point, omega = 0, is the same
    q = Eigen::Quaterniond(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()) * q;
    q.normalize();
  }
}

}  // namespace

SpacetimeProblem::SpacetimeProblem(const SolveContext& ctx, std::vector<Node> nodes, const double* source)
    : ctx_(ctx), nodes_(std::move(nodes)) {
  const SceneInput& s = *ctx_.scene;
  const Preprocessed& pre = *ctx_.pre;
  const Targets& tg = *ctx_.targets;
  V_ = s.vertices;
  M_ = pre.meshVertices;
  const int N = int(nodes_.size());
  pos_.assign(size_t(N) * M_ * 3, 0.0);
  var_.assign(size_t(N) * M_, -1);
  nodeBlock_.assign(N, -1);
  for (int t = 0; t < N; t++) {
    const int f = nodes_[t].frame;
    if (f < 0 || f >= s.frames) throw std::invalid_argument("a problem node lies outside the clip");
    if (t > 0 && f <= nodes_[t - 1].frame) throw std::invalid_argument("problem nodes must be in increasing frame order");
    std::copy_n(source + size_t(f) * V_ * 3, V_ * 3, pos(t, 0));
    std::copy(pre.ground.begin(), pre.ground.end(), pos(t, V_));
    if (!nodes_[t].free) continue;
    if (!blockNode_.empty() && blockNode_.back() != t - 1) throw std::invalid_argument("free nodes must be consecutive");
    int n = 0;
    for (int v = 0; v < V_; v++) {
      if (tg.planted[size_t(f) * V_ + v]) {
        std::copy_n(&tg.plantTarget[(size_t(f) * V_ + v) * 3], 3, pos(t, v));
      } else {
        var_[size_t(t) * M_ + v] = n++;
      }
    }
    nodeBlock_[t] = int(blockNode_.size());
    blockNode_.push_back(t);
    blockSize_.push_back(n);
  }
  if (ctx_.settings->solver == Solver::GaussNewton) {
    // dense 3n x 3n diagonal and two off-diagonal blocks per frame, matrix and factors
    double bytes = 0;
    for (int n : blockSize_) bytes += 6.0 * 8.0 * 9.0 * double(n) * n;
    if (bytes > kMaxGaussNewtonBytes)
      throw std::invalid_argument("Gauss-Newton on " + std::to_string(blockSize_.size()) + " frames needs " +
                                  std::to_string(int(bytes / (1 << 20))) + " MiB; use the local-global solver or MR (shorter problems)");
  }
  activePairs_.assign(blockNode_.size(), {});
  activeBalance_.assign(blockNode_.size(), {});
  rotation_.assign(blockNode_.size() * size_t(M_), Eigen::Quaterniond::Identity());
  const std::string key = ctx_.cache ? systemKey() : std::string();
  if (ctx_.cache) system_ = ctx_.cache->find(key);
  buildConstantPart(!system_);
  if (ctx_.cache && !ctx_.cache->find(key)) ctx_.cache->store(key, system_);
}

std::string SpacetimeProblem::systemKey() const {
  const Weights& W = ctx_.settings->weights;
  std::string k;
  k.reserve(64 + 8 * nodes_.size());
  auto add = [&k](double v) { k.append(reinterpret_cast<const char*>(&v), sizeof v); };
  for (const Node& n : nodes_) add(n.free ? n.frame + 0.5 : n.frame);
  for (double w : {W.laplacian, W.acceleration, W.velocity, W.bone, W.position, W.edit, W.ground, W.contact, W.approach}) add(w);
  const int lo = nodes_.front().frame, hi = nodes_.back().frame;
  for (const PositionEdit& e : ctx_.settings->edits) {
    if (e.frame + e.fadeOut < lo || e.frame - e.fadeIn > hi) continue;
    for (double v : {double(e.vertex), double(e.frame), double(e.fadeIn), double(e.fadeOut), e.weight}) add(v);
  }
  return k;
}

std::shared_ptr<const ConstantSystem> SystemCache::find(const std::string& key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = map_.find(key);
  return it == map_.end() ? nullptr : it->second;
}

void SystemCache::store(const std::string& key, std::shared_ptr<const ConstantSystem> system) {
  size_t bytes = 0;
  for (int t = 0; t < system->A.blocks(); t++)
    bytes += 2 * sizeof(double) * size_t(system->A.diag[t].size() + system->A.up1[t].size() + system->A.up2[t].size());
  std::lock_guard<std::mutex> lock(mutex_);
  if (bytes_ + bytes > maxBytes_ || map_.count(key)) return;
  bytes_ += bytes;
  map_[key] = std::move(system);
}

void SpacetimeProblem::addQuadratic(const Coef* k, int n, double w, BlockBandedMatrix& A,
                                    std::vector<Eigen::MatrixXd>& rhs, bool addMatrix, bool fixedToRhs,
                                    const double* target, int coordMask) {
  double fixedSum[3] = {0, 0, 0};
  if (fixedToRhs) {
    for (int a = 0; a < n; a++) {
      if (var(k[a].node, k[a].vertex) >= 0) continue;
      const double* p = pos(k[a].node, k[a].vertex);
      for (int c = 0; c < 3; c++) fixedSum[c] += k[a].c * p[c];
    }
  }
  for (int a = 0; a < n; a++) {
    const int i = var(k[a].node, k[a].vertex);
    if (i < 0) continue;
    const int ba = nodeBlock_[k[a].node];
    for (int c = 0; c < 3; c++) {
      if (!(coordMask & (1 << c))) continue;
      double r = 0;
      if (target) r += target[c];
      if (fixedToRhs) r -= fixedSum[c];
      rhs[ba](i, c) += w * k[a].c * r;
    }
    if (!addMatrix) continue;
    for (int b = 0; b < n; b++) {
      const int j = var(k[b].node, k[b].vertex);
      if (j < 0) continue;
      const int bb = nodeBlock_[k[b].node];
      const double v = w * k[a].c * k[b].c;
      if (bb == ba) A.diag[ba](i, j) += v;
      else if (bb == ba + 1) A.up1[ba](i, j) += v;
      else if (bb == ba + 2) A.up2[ba](i, j) += v;
      // bb < ba: the symmetric entry is added when the pair comes in the other order
    }
  }
}

void SpacetimeProblem::buildConstantPart(bool withMatrix) {
  const SceneInput& s = *ctx_.scene;
  const Preprocessed& pre = *ctx_.pre;
  const Settings& st = *ctx_.settings;
  const Weights& W = st.weights;
  auto sys = withMatrix ? std::make_shared<ConstantSystem>() : nullptr;
  BlockBandedMatrix& A0 = withMatrix ? sys->A : scratch_;
  if (withMatrix) A0.resize(blockSize_);
  rhs0_.resize(blockSize_.size());
  for (size_t b = 0; b < blockSize_.size(); b++) {
    rhs0_[b].setZero(blockSize_[b], 3);
    if (withMatrix) A0.diag[b].diagonal().array() += kTikhonov;
  }
  std::vector<Coef> k;
  // Laplacian rows: the matrix and the fixed vertices' share (targets come per iteration)
  for (size_t b = 0; b < blockNode_.size(); b++) {
    const int t = blockNode_[b];
    const LaplacianOperator& L = pre.laplacian[nodes_[t].frame];
    for (int r = 0; r < M_; r++) {
      k.clear();
      k.push_back({t, r, 1.0});
      for (int e = L.start[r]; e < L.start[r + 1]; e++) k.push_back({t, L.neighbour[e], -L.weight[e]});
      const double w = W.laplacian * (r >= V_ ? W.ground : 1.0);
      addQuadratic(k.data(), int(k.size()), w, A0, rhs0_, withMatrix, true, nullptr, 7);
    }
  }
  // acceleration of the displacement over consecutive node triples touching a free node
  for (int t = 1; t + 1 < int(nodes_.size()); t++) {
    if (!nodes_[t - 1].free && !nodes_[t].free && !nodes_[t + 1].free) continue;
    const double h1 = nodes_[t].frame - nodes_[t - 1].frame, h2 = nodes_[t + 1].frame - nodes_[t].frame;
    const double a[3] = {2.0 / (h1 * (h1 + h2)), -2.0 / (h1 * h2), 2.0 / (h2 * (h1 + h2))};
    const double w = W.acceleration * 0.5 * (h1 + h2);
    for (int v = 0; v < V_; v++) {
      Coef kk[3] = {{t - 1, v, a[0]}, {t, v, a[1]}, {t + 1, v, a[2]}};
      double r[3] = {0, 0, 0};
      for (int q = 0; q < 3; q++) {
        const double* ref = &s.positions[(size_t(nodes_[t - 1 + q].frame) * V_ + v) * 3];
        for (int c = 0; c < 3; c++) r[c] += a[q] * ref[c];
      }
      addQuadratic(kk, 3, w, A0, rhs0_, withMatrix, true, r, 7);
    }
  }
  // velocity of the displacement over consecutive node pairs touching a free node:
  // h |(D1 - D0) / h|^2, D = X - X_ref (eq. 6's quantity, per frame)
  if (W.velocity > 0) {
    for (int t = 1; t < int(nodes_.size()); t++) {
      if (!nodes_[t - 1].free && !nodes_[t].free) continue;
      const double h = nodes_[t].frame - nodes_[t - 1].frame;
      for (int v = 0; v < V_; v++) {
        Coef kk[2] = {{t - 1, v, -1.0 / h}, {t, v, 1.0 / h}};
        const double* r0 = &s.positions[(size_t(nodes_[t - 1].frame) * V_ + v) * 3];
        const double* r1 = &s.positions[(size_t(nodes_[t].frame) * V_ + v) * 3];
        const double r[3] = {(r1[0] - r0[0]) / h, (r1[1] - r0[1]) / h, (r1[2] - r0[2]) / h};
        addQuadratic(kk, 2, W.velocity * h, A0, rhs0_, withMatrix, true, r, 7);
      }
    }
  }
  // bones: constant matrix, fixed share now, targets per iteration
  for (size_t b = 0; b < blockNode_.size(); b++) {
    const int t = blockNode_[b];
    for (size_t i = 0; i < s.bones.size(); i++) {
      const Bone& bone = s.bones[i];
      Coef kk[2] = {{t, bone.a, 1.0}, {t, bone.b, -1.0}};
      addQuadratic(kk, 2, W.bone * pre.boneWeight[i], A0, rhs0_, withMatrix, true, nullptr, 7);
    }
    for (const Preprocessed::Contact& c : pre.contacts[nodes_[t].frame]) {
      const double w = W.contact * c.weight;
      Coef kk[2] = {{t, c.a, 1.0}, {t, c.b, -1.0}};
      addQuadratic(kk, 2, w, A0, rhs0_, withMatrix, true, nullptr, 7);
    }
    for (const CharacterInfo& ch : s.characters) {
      Coef kk[1] = {{t, ch.root, 1.0}};
      addQuadratic(kk, 1, W.position, A0, rhs0_, withMatrix, false, nullptr, 7);
    }
    const int f = nodes_[t].frame;
    for (const Targets::Approach& ap : ctx_.targets->approach[f]) {
      Coef kk[1] = {{t, ap.vertex, 1.0}};
      addQuadratic(kk, 1, W.approach * ap.weight, A0, rhs0_, withMatrix, false, ap.target, 7);
    }
    for (const PositionEdit& e : st.edits) {
      const int d = f - e.frame;
      const int fade = d < 0 ? e.fadeIn : e.fadeOut;
      if (std::abs(d) > fade) continue;
      const double phi = 1.0 - double(std::abs(d)) / double(fade + 1);
      Coef kk[1] = {{t, e.vertex, 1.0}};
      addQuadratic(kk, 1, (e.weight > 0 ? e.weight : W.edit) * phi, A0, rhs0_, withMatrix, false, e.target.data(), 7);
    }
  }
  if (withMatrix) {
    if (!sys->chol.factorize(sys->A)) throw std::runtime_error("the spacetime system is not positive definite");
    system_ = std::move(sys);
  }
}

// The objective after an iteration, from the residuals (residuals.h): Laplacian deformation
// against this iteration's targets, bones and contacts at their target lengths, acceleration
// of the displacement over the triples, root layout (capsule and balance terms are left out:
// they come and go with the active set).
double SpacetimeProblem::objective(const std::vector<Eigen::Vector3d>& targetDelta) const {
  const SceneInput& s = *ctx_.scene;
  const Preprocessed& pre = *ctx_.pre;
  const Targets& tg = *ctx_.targets;
  const Weights& W = ctx_.settings->weights;
  double e = 0;
  for (size_t b = 0; b < blockNode_.size(); b++) {
    const int t = blockNode_[b];
    const int f = nodes_[t].frame;
    const LaplacianOperator& L = pre.laplacian[f];
    for (int r = 0; r < M_; r++) {
      // laplacianResidual (residuals.h), without gathering the neighbours: this runs every
      // iteration for the acceleration's safeguard
      Eigen::Vector3d res = vec(pos(t, r)) - targetDelta[b * M_ + r];
      for (int k = L.start[r]; k < L.start[r + 1]; k++) res -= L.weight[k] * vec(pos(t, L.neighbour[k]));
      e += W.laplacian * (r >= V_ ? W.ground : 1.0) * res.squaredNorm();
    }
    for (size_t i = 0; i < s.bones.size(); i++) {
      const double r = boneResidual(vec(pos(t, s.bones[i].a)), vec(pos(t, s.bones[i].b)), tg.boneLength[i]);
      e += W.bone * pre.boneWeight[i] * r * r;
    }
    for (const Preprocessed::Contact& c : pre.contacts[f]) {
      const double r = contactResidual(vec(pos(t, c.a)), vec(pos(t, c.b)), c.distance * edgeScale(tg, c.a, c.b, V_));
      e += W.contact * c.weight * r * r;
    }
    for (const CharacterInfo& ch : s.characters)
      e += W.position * (vec(pos(t, ch.root)) - vec(&tg.naive[(size_t(f) * V_ + ch.root) * 3])).squaredNorm();
  }
  for (int t = 1; t + 1 < int(nodes_.size()); t++) {
    if (!nodes_[t - 1].free && !nodes_[t].free && !nodes_[t + 1].free) continue;
    const double h1 = nodes_[t].frame - nodes_[t - 1].frame, h2 = nodes_[t + 1].frame - nodes_[t].frame;
    for (int v = 0; v < V_; v++) {
      Eigen::Vector3d x[3], ref[3];
      for (int q = 0; q < 3; q++) { x[q] = vec(pos(t - 1 + q, v)); ref[q] = vec(&s.positions[(size_t(nodes_[t - 1 + q].frame) * V_ + v) * 3]); }
      e += W.acceleration * 0.5 * (h1 + h2) * accelerationResidual(x, ref, h1, h2).squaredNorm();
    }
  }
  for (int t = 1; W.velocity > 0 && t < int(nodes_.size()); t++) {
    if (!nodes_[t - 1].free && !nodes_[t].free) continue;
    const double h = nodes_[t].frame - nodes_[t - 1].frame;
    for (int v = 0; v < V_; v++) {
      const Eigen::Vector3d x0 = vec(pos(t - 1, v)), x1 = vec(pos(t, v));
      const Eigen::Vector3d r0 = vec(&s.positions[(size_t(nodes_[t - 1].frame) * V_ + v) * 3]), r1 = vec(&s.positions[(size_t(nodes_[t].frame) * V_ + v) * 3]);
      e += W.velocity * h * velocityResidual(x0, x1, r0, r1, h).squaredNorm();
    }
  }
  return e;
}

// (A0 + sum_j w_j u_j u_j^T) x = b by the Woodbury identity around A0's factors:
//   x = x0 - Z (W^-1 + U^T Z)^-1 U^T x0,  x0 = A0^-1 b,  Z = A0^-1 U,
// per coordinate over the terms acting on it. A term's coefficients stay fixed while it is
// active (capsule pairs keep their closest points, balance its mass weights), so its column of Z
// is solved once, when it joins; an iteration then costs one solve and k x k algebra.
void SpacetimeProblem::solveWoodbury(const BlockBandedCholesky& chol0, std::vector<Eigen::MatrixXd>& b) {
  const int B = int(b.size());
  std::vector<int> column(extra_.size());
  std::vector<int> joining;
  for (size_t j = 0; j < extra_.size(); j++) {
    auto it = zColumn_.find(extra_[j].key);
    if (it == zColumn_.end()) { joining.push_back(int(j)); column[j] = -1; }
    else column[j] = it->second;
  }
  if (!joining.empty()) {
    const int K0 = z_.empty() ? 0 : int(z_[0].cols()), n = int(joining.size());
    std::vector<Eigen::MatrixXd> u(B);
    for (int k = 0; k < B; k++) u[k].setZero(blockSize_[k], n);
    for (int q = 0; q < n; q++)
      for (const Coef& c : extra_[joining[q]].coefs)
        if (var(c.node, c.vertex) >= 0) u[nodeBlock_[c.node]](var(c.node, c.vertex), q) += c.c;
    chol0.solveInPlace(u);
    z_.resize(B);
    for (int k = 0; k < B; k++) {
      z_[k].conservativeResize(blockSize_[k], K0 + n);
      z_[k].rightCols(n) = u[k];
    }
    for (int q = 0; q < n; q++) { zColumn_[extra_[joining[q]].key] = K0 + q; column[joining[q]] = K0 + q; }
  }
  chol0.solveInPlace(b);
  // u^T v: a term's coefficients against column col of the stacked vector v
  auto dot = [&](const Extra& e, const std::vector<Eigen::MatrixXd>& v, int col) {
    double d = 0;
    for (const Coef& c : e.coefs) {
      const int i = var(c.node, c.vertex);
      if (i >= 0) d += c.c * v[nodeBlock_[c.node]](i, col);
    }
    return d;
  };
  for (int coord = 0; coord < 3; coord++) {
    std::vector<int> J;
    for (size_t j = 0; j < extra_.size(); j++) if (extra_[j].mask & (1 << coord)) J.push_back(int(j));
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
// factors serve until the set of terms grows.
void SpacetimeProblem::refactorWithExtras() {
  std::vector<Eigen::MatrixXd> unused(blockSize_.size());
  for (size_t k = 0; k < unused.size(); k++) unused[k].setZero(blockSize_[k], 3);
  BlockBandedMatrix Ay = system_->A;
  xzSeparate_ = false;
  for (const Extra& e : extra_) {
    if (e.mask == 7) addQuadratic(e.coefs.data(), int(e.coefs.size()), e.w, Ay, unused, true, false, nullptr, 7);
    else xzSeparate_ = true;
  }
  if (!cy_.factorize(Ay)) throw std::runtime_error("the spacetime system is not positive definite");
  if (xzSeparate_) {
    for (const Extra& e : extra_)
      if (e.mask != 7) addQuadratic(e.coefs.data(), int(e.coefs.size()), e.w, Ay, unused, true, false, nullptr, 7);
    if (!cxz_.factorize(Ay)) throw std::runtime_error("the spacetime system is not positive definite");
  }
  factoredTerms_ = int(extra_.size());
}

void SpacetimeProblem::solveWithFactors(std::vector<Eigen::MatrixXd>& rhs) const {
  if (!xzSeparate_) { cy_.solveInPlace(rhs); return; }
  const int B = int(rhs.size());
  std::vector<Eigen::MatrixXd> ry(B), rxz(B);
  for (int k = 0; k < B; k++) {
    ry[k] = rhs[k].col(1);
    rxz[k].resize(rhs[k].rows(), 2);
    rxz[k].col(0) = rhs[k].col(0);
    rxz[k].col(1) = rhs[k].col(2);
  }
  cy_.solveInPlace(ry);
  cxz_.solveInPlace(rxz);
  for (int k = 0; k < B; k++) {
    rhs[k].col(1) = ry[k].col(0);
    rhs[k].col(0) = rxz[k].col(0);
    rhs[k].col(2) = rxz[k].col(1);
  }
}

// The local step at the current positions: this iteration's Laplacian targets (each
// neighbourhood's fitted rotation), bone, contact and layout targets in the right-hand side,
// and the capsule pairs and balance terms now active (extra_). Adds to out.penalty the
// capsule and balance terms' energy, which objective() leaves out.
SpacetimeProblem::LocalStep SpacetimeProblem::localStep(int it, double mu, std::vector<Eigen::MatrixXd>& rhs,
                                                        std::vector<Eigen::Vector3d>& targetDelta) {
  const SceneInput& s = *ctx_.scene;
  const Preprocessed& pre = *ctx_.pre;
  const Settings& st = *ctx_.settings;
  const Targets& tg = *ctx_.targets;
  const Weights& W = st.weights;
  const int B = int(blockNode_.size());
  const bool gaussNewton = st.solver == Solver::GaussNewton;
  std::vector<double> refMesh(M_ * 3);
  std::vector<Coef> k;
  directional_.clear();
  for (int b = 0; b < B; b++) rhs[b] = rhs0_[b];
  extra_.clear();
  LocalStep out;
  for (int b = 0; b < B; b++) {
    const int t = blockNode_[b];
    const int f = nodes_[t].frame;
    // rhs += w c * target for a free vertex (the right-hand side of a term's fixed matrix part)
    auto scatter = [&](int vertex, double wc, const double* target) {
      const int i = var(t, vertex);
      if (i < 0) return;
      rhs[b](i, 0) += wc * target[0];
      rhs[b](i, 1) += wc * target[1];
      rhs[b](i, 2) += wc * target[2];
    };
    // Laplacian targets delta'(mu) from the reference frame, edges scaled
    std::copy_n(&s.positions[size_t(f) * V_ * 3], V_ * 3, refMesh.begin());
    std::copy(pre.ground.begin(), pre.ground.end(), refMesh.begin() + V_ * 3);
    const LaplacianOperator& L = pre.laplacian[f];
    for (int r = 0; r < M_; r++) {
      Eigen::Vector3d dv(0, 0, 0);
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      const bool rotates = st.rotationInvariant && r < V_;  // ground points keep their frame
      const Eigen::Vector3d pr = vec(pos(t, r));
      for (int e = L.start[r]; e < L.start[r + 1]; e++) {
        const int q = L.neighbour[e];
        const double sc = morphedScale(edgeScale(tg, r, q, V_), mu) * L.weight[e];
        const Eigen::Vector3d refEdge(refMesh[3 * r] - refMesh[3 * q], refMesh[3 * r + 1] - refMesh[3 * q + 1], refMesh[3 * r + 2] - refMesh[3 * q + 2]);
        dv += sc * refEdge;
        if (rotates) cov.noalias() += (L.weight[e] * (pr - vec(pos(t, q)))) * refEdge.transpose();
      }
      if (rotates) {
        Eigen::Quaterniond& q = rotation_[size_t(b) * M_ + r];
        fitRotation(cov, q);
        dv = q * dv;
      }
      targetDelta[size_t(b) * M_ + r] = dv;
      const double* d = dv.data();
      const double w = W.laplacian * (r >= V_ ? W.ground : 1.0);
      scatter(r, w, d);
      for (int e = L.start[r]; e < L.start[r + 1]; e++) scatter(L.neighbour[e], -w * L.weight[e], d);
    }
    // bones: current direction, morphed length
    for (size_t i = 0; i < s.bones.size(); i++) {
      const Bone& bone = s.bones[i];
      Eigen::Vector3d dir = vec(pos(t, bone.a)) - vec(pos(t, bone.b));
      double len = dir.norm();
      if (len < 1e-9) {
        dir = vec(&s.positions[(size_t(f) * V_ + bone.a) * 3]) - vec(&s.positions[(size_t(f) * V_ + bone.b) * 3]);
        len = std::max(dir.norm(), 1e-9);
      }
      const double l = pre.boneLength[i] + mu * (tg.boneLength[i] - pre.boneLength[i]);
      const Eigen::Vector3d r = dir * (l / len);
      const double w = W.bone * pre.boneWeight[i];
      scatter(bone.a, w, r.data());
      scatter(bone.b, -w, r.data());
      if (gaussNewton) directional_.push_back({{{t, bone.a, 1.0}, {t, bone.b, -1.0}}, 2, w, dir / len});
    }
    // contacts keep their (scaled) distance along the current direction
    for (const Preprocessed::Contact& c : pre.contacts[f]) {
      const double w = W.contact * c.weight;
      Eigen::Vector3d dir = vec(pos(t, c.a)) - vec(pos(t, c.b));
      const double len = dir.norm();
      if (len < 1e-9) continue;
      const double target = c.distance * morphedScale(0.5 * (tg.vertexScale[c.a] + tg.vertexScale[c.b]), mu);
      const Eigen::Vector3d r = dir * (target / len);
      scatter(c.a, w, r.data());
      scatter(c.b, -w, r.data());
      if (gaussNewton) directional_.push_back({{{t, c.a, 1.0}, {t, c.b, -1.0}}, 2, w, dir / len});
    }
    // morph layout of each root
    for (const CharacterInfo& ch : s.characters) {
      double r[3];
      for (int c = 0; c < 3; c++) {
        const size_t o = (size_t(f) * V_ + ch.root) * 3 + c;
        r[c] = s.positions[o] + mu * (tg.naive[o] - s.positions[o]);
      }
      scatter(ch.root, W.position, r);
    }
    // capsules: pairs closer than they may be. Not on the first iteration: its positions are
    // the initial guess (unscaled bodies with scaled radii), whose overlaps are not the solution's.
    if (st.collisions && it > 0) {
      // broad phase: one box per capsule
      boxLo_.resize(s.bones.size());
      boxHi_.resize(s.bones.size());
      for (size_t i = 0; i < s.bones.size(); i++) {
        const double r = morphedScale(tg.boneScale[i], mu) * s.bones[i].radius;
        const Eigen::Vector3d a = vec(pos(t, s.bones[i].a)), c = vec(pos(t, s.bones[i].b));
        boxLo_[i] = a.cwiseMin(c).array() - r;
        boxHi_[i] = a.cwiseMax(c).array() + r;
      }
      for (size_t pi = 0; pi < pre.capsulePairs.size(); pi++) {
        const auto [i, j] = pre.capsulePairs[pi];
        auto& active = activePairs_[b];
        auto found = std::find_if(active.begin(), active.end(), [&](const ActivePair& q) { return q.pair == int(pi); });
        const bool wasActive = found != active.end();
        if (!wasActive && ((boxHi_[i] < boxLo_[j]).any() || (boxHi_[j] < boxLo_[i]).any())) continue;
        const Bone &P = s.bones[i], &Q = s.bones[j];
        const double ri = morphedScale(tg.boneScale[i], mu) * P.radius, rj = morphedScale(tg.boneScale[j], mu) * Q.radius;
        const Eigen::Vector3d a = vec(pos(t, P.a)), bb = vec(pos(t, P.b)), c = vec(pos(t, Q.a)), d = vec(pos(t, Q.b));
        const SegmentClosest cl = closestSegmentPoints(a, bb, c, d);
        if (!wasActive && cl.distance >= ri + rj) continue;
        const double* R = &s.positions[size_t(f) * V_ * 3];
        const double dref = closestSegmentPoints(vec(R + 3 * P.a), vec(R + 3 * P.b), vec(R + 3 * Q.a), vec(R + 3 * Q.b)).distance;
        // a pair that already touches in the reference may keep touching, at the scaled distance
        const double pairScale = 0.5 * (morphedScale(tg.boneScale[i], mu) + morphedScale(tg.boneScale[j], mu));
        const double allowed = std::min(ri + rj, dref * pairScale);
        if (!wasActive && cl.distance >= allowed) continue;
        // A pair found colliding keeps its term, on the closest points found then, for the rest of
        // the problem (holding it at its distance once separated): the active set does not flip
        // between iterations and the matrix changes only when a new pair joins.
        if (!wasActive) found = active.insert(active.end(), {int(pi), cl.u, cl.v});
        const double u = found->u, v = found->v;
        const Eigen::Vector3d pa = a + u * (bb - a), pb = c + v * (d - c);
        Eigen::Vector3d n = pa - pb;
        const double dist = n.norm();
        if (dist < 1e-9) continue;  // no separating direction: leave it to the mesh
        n /= dist;
        const double sep = std::max(dist, allowed);
        if (dist < allowed) {
          out.activeCollisions++;
          out.penalty += W.collision * (allowed - dist) * (allowed - dist);
        }
        Coef kk[4] = {{t, P.a, 1 - u}, {t, P.b, u}, {t, Q.a, -(1 - v)}, {t, Q.b, -v}};
        const Eigen::Vector3d r = sep * n;
        addQuadratic(kk, 4, W.collision, scratch_, rhs, false, true, r.data(), 7);
        extra_.push_back({std::vector<Coef>(kk, kk + 4), W.collision, 7, int64_t(b) * int64_t(pre.capsulePairs.size()) + int64_t(pi)});
        if (gaussNewton) directional_.push_back({{kk[0], kk[1], kk[2], kk[3]}, 4, W.collision, n});
      }
    }
  }
  // balance: centre of gravity over the support polygon of the planted feet
  if (st.balance) {
    for (int b = 0; b < B; b++) {
      const int t = blockNode_[b];
      const int f = nodes_[t].frame;
      for (size_t ch = 0; ch < s.characters.size(); ch++) {
        std::vector<Eigen::Vector2d> pts;
        for (const Foot& foot : s.characters[ch].feet) {
          for (int v : {foot.ankle, foot.toe}) {
            if (v < 0 || !tg.planted[size_t(f) * V_ + v]) continue;
            const double* p = pos(t, v);
            for (int sx : {-1, 1}) for (int sz : {-1, 1}) pts.emplace_back(p[0] + sx * kFootHalfWidth, p[2] + sz * kFootHalfWidth);
          }
        }
        if (pts.empty() || pre.massWeights[ch].empty()) continue;
        const auto poly = supportPolygon(pts);
        Eigen::Vector2d cog(0, 0);
        for (auto [v, w] : pre.massWeights[ch]) cog += w * Eigen::Vector2d(pos(t, v)[0], pos(t, v)[2]);
        const Eigen::Vector2d cop = closestPointInPolygon(poly, cog);
        auto& active = activeBalance_[b];
        const bool wasActive = std::find(active.begin(), active.end(), int(ch)) != active.end();
        const bool outside = (cop - cog).norm() >= 1e-6;
        if (!wasActive && !outside) continue;
        if (!wasActive) active.push_back(int(ch));  // kept, like capsule pairs
        if (outside) {
          out.activeBalance++;
          out.penalty += W.balance * (cop - cog).squaredNorm();
        }
        k.clear();
        for (auto [v, w] : pre.massWeights[ch]) k.push_back({t, v, w});
        const double r[3] = {cop.x(), 0.0, cop.y()};
        addQuadratic(k.data(), int(k.size()), W.balance, scratch_, rhs, false, true, r, 1 | 4);
        extra_.push_back({k, W.balance, 1 | 4, -1 - (int64_t(b) * int64_t(s.characters.size()) + int64_t(ch))});
      }
    }
  }
  return out;
}

std::vector<Eigen::MatrixXd> SpacetimeProblem::freePositions() const {
  std::vector<Eigen::MatrixXd> m(blockSize_.size());
  for (size_t b = 0; b < blockSize_.size(); b++) {
    m[b].resize(blockSize_[b], 3);
    for (int v = 0; v < V_; v++) {
      const int i = var(blockNode_[b], v);
      if (i >= 0) m[b].row(i) = Eigen::RowVector3d(pos(blockNode_[b], v));
    }
  }
  return m;
}

void SpacetimeProblem::setFreePositions(const std::vector<Eigen::MatrixXd>& m) {
  for (size_t b = 0; b < blockSize_.size(); b++)
    for (int v = 0; v < V_; v++) {
      const int i = var(blockNode_[b], v);
      if (i < 0) continue;
      double* p = pos(blockNode_[b], v);
      p[0] = m[b](i, 0); p[1] = m[b](i, 1); p[2] = m[b](i, 2);
    }
}

std::vector<IterationStats> SpacetimeProblem::solve(int iterations, int morphIterations, double* out, const CancelFn& cancel) {
  const SceneInput& s = *ctx_.scene;
  const Settings& st = *ctx_.settings;
  const Targets& tg = *ctx_.targets;
  const int B = int(blockNode_.size());
  std::vector<IterationStats> stats;
  if (B == 0) return stats;
  const BlockBandedCholesky& chol0 = system_->chol;
  std::vector<Eigen::MatrixXd> rhs(B);
  std::vector<Eigen::Vector3d> targetDelta(size_t(B) * M_);  // this iteration's Laplacian targets
  const bool gaussNewton = st.solver == Solver::GaussNewton;
  // Anderson acceleration of the local-global iterations (once the morph is done, as it moves
  // the targets): the free positions as one vector, in the layout of rhs (per block, n x 3
  // column-major)
  const bool accelerate = !gaussNewton && st.anderson > 0;
  AndersonAcceleration anderson(std::max(1, st.anderson));
  int freeCount = 0;
  for (int n : blockSize_) freeCount += 3 * n;
  auto gather = [&](const std::vector<Eigen::MatrixXd>& m) {
    Eigen::VectorXd v(freeCount);
    for (int b = 0, o = 0; b < B; o += int(m[b].size()), b++) v.segment(o, m[b].size()) = Eigen::Map<const Eigen::VectorXd>(m[b].data(), m[b].size());
    return v;
  };
  auto scatterTo = [&](const Eigen::VectorXd& v, std::vector<Eigen::MatrixXd>& m) {
    for (int b = 0, o = 0; b < B; o += int(m[b].size()), b++) Eigen::Map<Eigen::VectorXd>(m[b].data(), m[b].size()) = v.segment(o, m[b].size());
  };
  Eigen::VectorXd plain;  // the last un-accelerated update G(x)
  double previousEnergy = std::numeric_limits<double>::infinity();
  bool extrapolated = false;
  for (int it = 0; it < iterations; it++) {
    if (cancel && cancel()) { cancelled_ = true; break; }
    const double mu = morphIterations > 0 ? std::min(1.0, double(it + 1) / morphIterations) : 1.0;
    LocalStep local = localStep(it, mu, rhs, targetDelta);
    const bool accelerating = accelerate && mu == 1.0;
    Eigen::VectorXd x;
    if (accelerating) {
      const double e = objective(targetDelta) + local.penalty;
      if (extrapolated && e > previousEnergy) {
        // the accelerated point is worse than its predecessor: take the plain update instead
        std::vector<Eigen::MatrixXd> m = freePositions();
        scatterTo(plain, m);
        setFreePositions(m);
        anderson.reset();
        local = localStep(it, mu, rhs, targetDelta);
        previousEnergy = objective(targetDelta) + local.penalty;
      } else {
        previousEnergy = e;
      }
      x = gather(freePositions());
    }
    // global step: the fixed factorisation, or with active capsule/balance terms either
    // the Woodbury identity around it (up to kMaxWoodburyTerms) or a new factorisation; or the
    // Gauss-Newton step
    if (gaussNewton && solveGaussNewton(rhs)) {
      if (st.backtracking) backtrackGaussNewtonStep(rhs, targetDelta);
    } else if (extra_.empty()) {
      chol0.solveInPlace(rhs);
    } else if (int(extra_.size()) <= kMaxWoodburyTerms) {
      solveWoodbury(chol0, rhs);
    } else {
      if (int(extra_.size()) != factoredTerms_) refactorWithExtras();
      solveWithFactors(rhs);
    }
    extrapolated = false;
    if (accelerating && it + 1 < iterations) {  // the last iteration returns a plain update
      plain = gather(rhs);
      const Eigen::VectorXd next = anderson.next(x, plain);
      extrapolated = true;
      scatterTo(next, rhs);
    }
    setFreePositions(rhs);
    double err = 0;
    int count = 0;
    for (int b = 0; b < B; b++) {
      const int t = blockNode_[b];
      for (size_t i = 0; i < s.bones.size(); i++) {
        const double len = (vec(pos(t, s.bones[i].a)) - vec(pos(t, s.bones[i].b))).norm();
        err += std::abs(len - tg.boneLength[i]) / tg.boneLength[i];
        count++;
      }
    }
    IterationStats is;
    // the objective costs about a tenth of an iteration: every iteration when traced, else the last
    is.energy = (st.traceEnergy || it + 1 == iterations) ? objective(targetDelta) : -1.0;
    is.iteration = it + 1;
    is.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - setUp_).count();
    is.boneErrorPct = count ? 100.0 * err / count : 0.0;
    is.activeCollisions = local.activeCollisions;
    is.activeBalance = local.activeBalance;
    stats.push_back(is);
  }
  for (int b = 0; b < B; b++) {
    const int t = blockNode_[b];
    std::copy_n(pos(t, 0), V_ * 3, out + size_t(nodes_[t].frame) * V_ * 3);
  }
  return stats;
}

}  // namespace duet

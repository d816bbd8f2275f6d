// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/spacetime_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "solver/anderson.h"

namespace duet {
namespace {

constexpr double kTikhonov = 1e-9;
constexpr int kMaxWoodburyTerms = 48;  // more active terms than this: refactorise instead
#ifdef __EMSCRIPTEN__
constexpr double kMaxGaussNewtonBytes = 320.0 * (1 << 20);  // fits the module's fixed 512 MiB beside a scene
#else
constexpr double kMaxGaussNewtonBytes = 2048.0 * (1 << 20);
#endif

}  // namespace

std::shared_ptr<const ConstantSystem> SystemCache::find(const std::string& key) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = map_.find(key);
  return it == map_.end() ? nullptr : it->second;
}

void SystemCache::store(const std::string& key, std::shared_ptr<const ConstantSystem> system) {
  const size_t bytes = system->chol.bytes();
  std::lock_guard<std::mutex> lock(mutex_);
  if (bytes_ + bytes > maxBytes_ || map_.count(key)) return;
  bytes_ += bytes;
  map_[key] = std::move(system);
}

SpacetimeProblem::SpacetimeProblem(const SolveContext& ctx, std::vector<Node> nodes, const double* source,
                                   int sourceFirst)
    : state_(ctx, std::move(nodes), source, sourceFirst), terms_(makeTerms(*ctx.settings)) {
  if (ctx.settings->solver == Solver::GaussNewton) {
    // dense 3n x 3n diagonal and two off-diagonal blocks per frame, matrix and factors
    double bytes = 0;
    for (int n : state_.blockSize) bytes += 6.0 * 8.0 * 9.0 * double(n) * n;
    if (bytes > kMaxGaussNewtonBytes)
      throw std::invalid_argument("Gauss-Newton on " + std::to_string(state_.blocks()) + " frames needs " +
                                  std::to_string(int(bytes / (1 << 20))) +
                                  " MiB; use the local-global solver or MR (shorter problems)");
  }
  const std::string key = ctx.cache ? systemKey() : std::string();
  if (ctx.cache) system_ = ctx.cache->find(key);
  buildConstantPart(!system_);
  if (ctx.cache && !ctx.cache->find(key)) ctx.cache->store(key, system_);
}

std::string SpacetimeProblem::systemKey() const {
  std::string k;
  k.reserve(64 + 8 * state_.nodes.size());
  for (const Node& n : state_.nodes) appendNumber(k, n.free ? n.frame + 0.5 : n.frame);
  for (const NamedTerm& t : terms_) t.term->appendKey(state_, k);
  return k;
}

// A (when not null) and rhs: the constant terms' sums, A with the Tikhonov diagonal; a term's
// matrix entries do not depend on the right-hand side, so A is the same with rhs0_ or a scratch
void SpacetimeProblem::assembleConstant(BlockBandedMatrix* A, std::vector<Eigen::MatrixXd>& rhs) const {
  if (A) {
    A->resize(state_.blockSize);
    for (size_t b = 0; b < state_.blockSize.size(); b++) A->diag[b].diagonal().array() += kTikhonov;
  }
  rhs.resize(state_.blockSize.size());
  for (size_t b = 0; b < state_.blockSize.size(); b++) rhs[b].setZero(state_.blockSize[b], 3);
  NormalEquations eq{A, &rhs};
  for (const NamedTerm& t : terms_) t.term->addConstant(state_, eq);
}

void SpacetimeProblem::buildConstantPart(bool withMatrix) {
  assembleConstant(withMatrix ? &A0_ : nullptr, rhs0_);
  if (!withMatrix) return;
  auto sys = std::make_shared<ConstantSystem>();
  if (!sys->chol.factorize(A0_)) throw std::runtime_error("the spacetime system is not positive definite");
  system_ = std::move(sys);
}

const BlockBandedMatrix& SpacetimeProblem::constantMatrix() {
  if (A0_.blocks() != state_.blocks()) {  // the factors came from the cache
    std::vector<Eigen::MatrixXd> unused;
    assembleConstant(&A0_, unused);
  }
  return A0_;
}

double SpacetimeProblem::objective() const {
  double e = 0;
  for (const NamedTerm& t : terms_)
    if (t.use == EnergyUse::Objective) e += t.term->energy(state_);
  return e;
}

double SpacetimeProblem::boneErrorPct() const {
  const SceneInput& s = *state_.ctx.scene;
  const Targets& tg = *state_.ctx.targets;
  double err = 0;
  int count = 0;
  for (int b = 0; b < state_.blocks(); b++) {
    const int t = state_.blockNode[b];
    for (size_t i = 0; i < s.bones.size(); i++) {
      const double len = (state_.at(t, s.bones[i].a) - state_.at(t, s.bones[i].b)).norm();
      err += std::abs(len - tg.boneLength[i]) / tg.boneLength[i];
      count++;
    }
  }
  return count ? 100.0 * err / count : 0.0;
}

double SpacetimeProblem::safeguardEnergyAtLocalStep() const {
  // the objective's sum first, then the active-set terms: objective()'s order
  auto energy = [&](size_t k) { return std::isnan(stepEnergy_[k]) ? terms_[k].term->energy(state_) : stepEnergy_[k]; };
  double e = 0;
  for (size_t k = 0; k < terms_.size(); k++)
    if (terms_[k].use == EnergyUse::Objective) e += energy(k);
  for (size_t k = 0; k < terms_.size(); k++)
    if (terms_[k].use == EnergyUse::Safeguard) e += energy(k);
  return e;
}

// The local step at the current positions: every term's targets into the right-hand side (from
// the constant one), the capsule pairs and balance terms now active into extra_.
SpacetimeProblem::LocalStepStats SpacetimeProblem::localStep(int it, double mu, std::vector<Eigen::MatrixXd>& rhs) {
  for (int b = 0; b < state_.blocks(); b++) rhs[b] = rhs0_[b];
  extra_.clear();
  directional_.clear();
  LocalStep step;
  step.iteration = it;
  step.mu = mu;
  step.eq.rhs = &rhs;
  step.extra = &extra_;
  step.directional = state_.ctx.settings->solver == Solver::GaussNewton ? &directional_ : nullptr;
  stepEnergy_.resize(terms_.size());
  for (size_t k = 0; k < terms_.size(); k++) {
    step.energyHere = std::numeric_limits<double>::quiet_NaN();
    terms_[k].term->localStep(state_, step);
    stepEnergy_[k] = step.energyHere;
  }
  return {step.activeCollisions, step.activeBalance};
}

std::vector<IterationStats> SpacetimeProblem::solve(int iterations, int morphIterations, double* out,
                                                    const CancelFn& cancel, const StopFn& stopWhen) {
  const Settings& st = *state_.ctx.settings;
  const int B = state_.blocks();
  std::vector<IterationStats> stats;
  if (B == 0) return stats;
  const BlockBandedCholesky& chol0 = system_->chol;
  std::vector<Eigen::MatrixXd> rhs(B);
  const bool gaussNewton = st.solver == Solver::GaussNewton;
  // Anderson acceleration of the local-global iterations (once the morph is done, as it moves
  // the targets): the free positions as one vector, in the layout of rhs (per block, n x 3
  // column-major)
  const bool accelerate = !gaussNewton && st.anderson > 0;
  AndersonAcceleration anderson(std::max(1, st.anderson));
  int freeCount = 0;
  for (int n : state_.blockSize) freeCount += 3 * n;
  auto gather = [&](const std::vector<Eigen::MatrixXd>& m, Eigen::VectorXd& v) {
    v.resize(freeCount);
    for (int b = 0, o = 0; b < B; o += int(m[b].size()), b++)
      v.segment(o, m[b].size()) = Eigen::Map<const Eigen::VectorXd>(m[b].data(), m[b].size());
  };
  auto scatterTo = [&](const Eigen::VectorXd& v, std::vector<Eigen::MatrixXd>& m) {
    for (int b = 0, o = 0; b < B; o += int(m[b].size()), b++)
      Eigen::Map<Eigen::VectorXd>(m[b].data(), m[b].size()) = v.segment(o, m[b].size());
  };
  Eigen::VectorXd plain;  // the last un-accelerated update G(x)
  Eigen::VectorXd x;      // the iterate the update started from (kept: no allocation per iteration)
  double previousEnergy = std::numeric_limits<double>::infinity();
  bool extrapolated = false;
  for (int it = 0; it < iterations; it++) {
    if (cancel && cancel()) {
      cancelled_ = true;
      break;
    }
    const double mu = morphIterations > 0 ? std::min(1.0, double(it + 1) / morphIterations) : 1.0;
    LocalStepStats local = localStep(it, mu, rhs);
    const bool accelerating = accelerate && mu == 1.0;
    if (accelerating) {
      const double e = safeguardEnergyAtLocalStep();
      if (extrapolated && e > previousEnergy) {
        // the accelerated point is worse than its predecessor: take the plain update instead
        state_.setStackedFreePositions(plain);
        anderson.reset();
        local = localStep(it, mu, rhs);
        previousEnergy = safeguardEnergyAtLocalStep();
      } else {
        previousEnergy = e;
      }
      state_.stackedFreePositions(x);
    }
    // global step: the fixed factorisation, or with active capsule/balance terms either
    // the Woodbury identity around it (up to kMaxWoodburyTerms) or a new factorisation; or the
    // Gauss-Newton step
    if (gaussNewton && solveGaussNewton(rhs)) {
      if (st.backtracking) backtrackGaussNewtonStep(rhs);
    } else if (extra_.empty()) {
      chol0.solveInPlace(rhs, solveScratch_);
    } else if (int(extra_.size()) <= kMaxWoodburyTerms) {
      solveWoodbury(chol0, rhs);
    } else {
      if (!factored_ || extraKeys() != factoredKeys_) refactorWithExtras();
      solveWithFactors(rhs);
    }
    extrapolated = false;
    if (accelerating && it + 1 < iterations) {  // the last iteration returns a plain update
      gather(rhs, plain);
      const Eigen::VectorXd& next = anderson.next(x, plain);
      extrapolated = true;
      scatterTo(next, rhs);
    }
    state_.setFreePositions(rhs);
    IterationStats is;
    is.iteration = it + 1;
    is.boneErrorPct = boneErrorPct();
    const bool stopping = stopWhen && it + 1 < iterations && stopWhen(is);
    if (stopping && extrapolated) {  // end on a plain update, as the last iteration does
      scatterTo(plain, rhs);
      state_.setFreePositions(rhs);
      is.boneErrorPct = boneErrorPct();
    }
    // the objective costs about a tenth of an iteration: every iteration when traced, else the last
    if (st.traceEnergy || it + 1 == iterations || stopping) {
      is.energy = 0;
      for (const NamedTerm& t : terms_) {
        const double e = t.term->energy(state_);
        is.termEnergy.push_back(e);
        if (t.use == EnergyUse::Objective) is.energy += e;
      }
    }
    is.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - setUp_).count();
    is.activeCollisions = local.activeCollisions;
    is.activeBalance = local.activeBalance;
    stats.push_back(is);
    if (stopping) break;
  }
  for (int b = 0; out && b < B; b++) {
    const int t = state_.blockNode[b];
    std::copy_n(state_.pos(t, 0), state_.V * 3, out + size_t(state_.frameOf(t)) * state_.V * 3);
  }
  return stats;
}

}  // namespace duet

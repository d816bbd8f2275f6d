// Duet solver - one spacetime problem: a run of consecutive time nodes (frames), some free,
// some fixed, solved for the free frames' vertex positions.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The objective is the sum of the energy terms of terms/term_table.cpp (Laplacian deformation,
// ground anchoring, acceleration and velocity of the displacement, bone lengths, contacts, morph
// layout, foot-plant approach, posture edits, capsule separation, balance), each defined in its
// own file, with planted-foot vertices and ground points fixed (eliminated). This class composes
// them and knows none of their formulas.
//
// The solve is local-global: each iteration's local step asks every term for its targets at the
// current positions (bone directions, capsule normals, centres of pressure, fitted rotations),
// then the global step solves one linear least-squares problem. Its matrix is the same for x, y
// and z and, without active capsule or balance terms, the same in every iteration: factorised
// once (block-banded Cholesky), each iteration is then three back-substitutions; active terms
// are added by the Woodbury identity (spacetime_global_step.cpp). With Settings::solver =
// GaussNewton the same local step feeds a Gauss-Newton global step (spacetime_gauss_newton.cpp).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "solver/block_banded.h"
#include "solver/problem_state.h"
#include "solver/terms/term_table.h"
#include "solver/types.h"

namespace duet {

// The factors of a problem's constant normal matrix. They depend on the frames, the planted
// vertices, the weights and the posture edits, not on the scale factors: a slider change reuses
// them (SystemCache). The matrix itself is not kept with them (half the bytes: twice the problems
// in the cache); the few solves that read it (many active terms, Gauss-Newton) assemble it again.
struct ConstantSystem {
  BlockBandedCholesky chol;
};

class SystemCache {
 public:
  explicit SystemCache(size_t maxBytes = size_t(128) << 20) : maxBytes_(maxBytes) {}
  std::shared_ptr<const ConstantSystem> find(const std::string& key) const;
  void store(const std::string& key, std::shared_ptr<const ConstantSystem> system);

 private:
  mutable std::mutex mutex_;
  std::unordered_map<std::string, std::shared_ptr<const ConstantSystem>> map_;
  size_t bytes_ = 0, maxBytes_;  // beyond the bound new systems are not kept (memory, not speed, wins)
};

// The Gauss-Newton system at the current positions (3n unknowns per block, x y z interleaved):
// the constant matrix expanded to coordinates, the extra terms, minus w J^T P J of every
// direction-linearised term; rhs (n x 3 per block, the local-global one) becomes r (3n x 1).
void assembleGaussNewton(const ProblemState& s, const BlockBandedMatrix& A0, const std::vector<Eigen::MatrixXd>& rhs,
                         const std::vector<Extra>& extra, const std::vector<Directional>& directional,
                         BlockBandedMatrix& G, std::vector<Eigen::MatrixXd>& r);

class SpacetimeProblem {
 public:
  using Node = ProblemNode;

  // source: frames * vertices * 3 positions; fixed nodes read their values from it and free
  // nodes their initial guess (planted vertices are then set to their plant targets); frame f
  // at source + (f - sourceFirst) * vertices * 3 (ProblemState).
  SpacetimeProblem(const SolveContext& ctx, std::vector<Node> nodes, const double* source, int sourceFirst = 0);

  // Runs the iterations; morph ramps bone targets and layout from the reference to the scaled
  // body over the first morphIterations (0: scaled from the start). Writes the free frames to
  // out (frames * vertices * 3; null: read them from state()). Returns per-iteration statistics; stops early when
  // cancel() says so (cancelled() then reports true).
  // stopWhen: asked after every iteration but the last; true ends the solve there (on a plain
  // local-global update, not an accelerated one).
  using StopFn = std::function<bool(const IterationStats&)>;
  std::vector<IterationStats> solve(int iterations, int morphIterations, double* out, const CancelFn& cancel = nullptr,
                                    const StopFn& stopWhen = nullptr);

  bool cancelled() const { return cancelled_; }
  // The terms, in the table's order, and the objective: what the report and the tests read.
  const std::vector<NamedTerm>& terms() const { return terms_; }
  const ProblemState& state() const { return state_; }
  double objective() const;     // sum of the EnergyUse::Objective terms' energies
  double boneErrorPct() const;  // mean relative bone length error of the free frames (percent)

 private:
  struct LocalStepStats {
    int activeCollisions = 0, activeBalance = 0;
  };
  LocalStepStats localStep(int it, double mu, std::vector<Eigen::MatrixXd>& rhs);
  void assembleConstant(BlockBandedMatrix* A, std::vector<Eigen::MatrixXd>& rhs) const;
  void buildConstantPart(bool withMatrix);
  const BlockBandedMatrix& constantMatrix();  // A0, assembled again when the factors came from the cache
  std::string systemKey() const;
  // the objective and the active-set terms at the last local step's positions (call it before
  // they change): the energies the terms left in that step, the others evaluated
  double safeguardEnergyAtLocalStep() const;
  void solveWoodbury(const BlockBandedCholesky& chol0, std::vector<Eigen::MatrixXd>& b);
  void refactorWithExtras();
  void solveWithFactors(std::vector<Eigen::MatrixXd>& rhs) const;
  bool solveGaussNewton(std::vector<Eigen::MatrixXd>& rhs);
  void backtrackGaussNewtonStep(std::vector<Eigen::MatrixXd>& x);

  // first member: the set-up time includes the state's copy and the factorisation
  std::chrono::steady_clock::time_point setUp_ = std::chrono::steady_clock::now();
  ProblemState state_;
  std::vector<NamedTerm> terms_;
  std::vector<double> stepEnergy_;                // per term: LocalStep::energyHere of the last local step
  std::shared_ptr<const ConstantSystem> system_;  // constant part of the normal matrix, factorised
  BlockBandedMatrix A0_;                          // that matrix (empty until assembled: constantMatrix)
  std::vector<Eigen::MatrixXd> rhs0_;             // constant part of the right-hand side (3 columns)
  std::vector<Extra> extra_;                      // this iteration's capsule and balance terms
  std::vector<int64_t> extraKeys() const;
  std::vector<Directional> directional_;  // Gauss-Newton: this iteration's linearised terms
  BlockBandedCholesky cy_, cxz_;          // factors of A0 + extra terms
  std::vector<int64_t> factoredKeys_;     // the extra terms in cy_, cxz_ (their keys)
  bool factored_ = false;
  bool xzSeparate_ = false;
  std::unordered_map<int64_t, int> zColumn_;  // term key -> its column of z_
  std::vector<Eigen::MatrixXd> z_;            // per block: A0^-1 u of every term seen so far
  BlockBandedMatrix gnMatrix_;                // the 3n-block Gauss-Newton normal matrix
  BlockBandedCholesky gnFactors_;
  mutable SolveScratch solveScratch_;  // every solve's working vectors (one problem solves at a time)
  bool cancelled_ = false;
};

}  // namespace duet

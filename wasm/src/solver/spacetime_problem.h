// Duet solver - one spacetime problem: a run of consecutive time nodes (frames), some free,
// some fixed, solved for the free frames' vertex positions.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Objective over the free frames i (positions X_i, metres):
//   E =  wL  sum_i |L_i X_i - delta'_i|^2                        Laplacian deformation
//      + wA  sum_triples h |D''|^2, D = X - X_ref                 acceleration of the displacement
//      + wV  sum_pairs h |D'|^2, D' = (D1 - D0) / h                velocity of the displacement
//      + wB  sum_bones |x_a - x_b - l n_ab|^2                     bone length (n_ab: current direction)
//      + wP  sum_chars |x_root - naive_root|^2                    morph layout
//      + wE  sum_edits phi(t) |x_v - target|^2                    posture edits
//      + wC  sum_active |c1 - c2 - t n|^2                         capsule separation
//      + wBal sum_active |CoG_xz - CoP|^2                          balance (x and z)
// with planted-foot vertices and ground points fixed (eliminated). delta' are the reference
// Laplacian coordinates with every edge scaled by the mean scale of its two vertices, so a
// uniformly scaled body has no deformation energy. The triples' second difference is scaled
// for non-uniform spacing (keyframes): D'' = 2/(h1+h2) ((D2-D1)/h2 - (D1-D0)/h1), frames as
// the time unit. The acceleration term barely sees slow drift: a sway of angular frequency w
// (radians per frame) costs it w^2 times what it costs the velocity term (w^2 ~ 0.04 for a
// one-second sway), and such sways (bodies bobbing to follow the changing mesh and contacts,
// under-converged growth at the clip ends) were most of eq. 6's excess over the naive retarget.
//
// The solve is local-global: each iteration fixes the bone directions, capsule normals and
// centres of pressure from the current positions, then solves one linear least-squares
// problem. Its matrix is the same for x, y and z and, without active capsules or balance
// terms, the same in every iteration: factorised once (block-banded Cholesky), each iteration
// is then three back-substitutions. With Settings::solver = GaussNewton the same local step
// feeds a Gauss-Newton global step instead (spacetime_gauss_newton.cpp).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "solver/block_banded.h"
#include "solver/preprocess.h"
#include "solver/targets.h"
#include "solver/types.h"

namespace duet {

// The constant part of a problem's normal matrix and its factors. It depends on the frames,
// the planted vertices, the weights and the posture edits, not on the scale factors: a slider
// change reuses it (SystemCache).
struct ConstantSystem {
  BlockBandedMatrix A;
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

struct SolveContext {
  const SceneInput* scene = nullptr;
  const Preprocessed* pre = nullptr;
  const Settings* settings = nullptr;
  const Targets* targets = nullptr;
  SystemCache* cache = nullptr;  // optional
};

class SpacetimeProblem {
 public:
  struct Node {
    int frame = 0;
    bool free = false;
  };

  // source: frames * vertices * 3 positions; fixed nodes read their values from it and free
  // nodes their initial guess (planted vertices are then set to their plant targets).
  SpacetimeProblem(const SolveContext& ctx, std::vector<Node> nodes, const double* source);

  // Runs the iterations; morph ramps bone targets and layout from the reference to the scaled
  // body over the first morphIterations (0: scaled from the start). Writes the free frames to
  // out (frames * vertices * 3). Returns per-iteration statistics; stops early when cancel()
  // says so (cancelled() then reports true).
  std::vector<IterationStats> solve(int iterations, int morphIterations, double* out, const CancelFn& cancel = nullptr);

  bool cancelled() const { return cancelled_; }

 private:
  struct Coef { int node; int vertex; double c; };
  struct Extra { std::vector<Coef> coefs; double w; int mask; int64_t key; };  // w |sum c x|^2 on the masked coordinates; key: which term
  struct LocalStep { int activeCollisions = 0, activeBalance = 0; double penalty = 0; };
  LocalStep localStep(int it, double mu, std::vector<Eigen::MatrixXd>& rhs, std::vector<Eigen::Vector3d>& targetDelta);
  void buildConstantPart(bool withMatrix);
  std::string systemKey() const;
  double objective(const std::vector<Eigen::Vector3d>& targetDelta) const;
  void solveWoodbury(const BlockBandedCholesky& chol0, std::vector<Eigen::MatrixXd>& b);
  void refactorWithExtras();
  void solveWithFactors(std::vector<Eigen::MatrixXd>& rhs) const;
  // the free vertices' positions, per block n x 3 (the layout of the right-hand sides)
  std::vector<Eigen::MatrixXd> freePositions() const;
  void setFreePositions(const std::vector<Eigen::MatrixXd>& m);
  bool solveGaussNewton(std::vector<Eigen::MatrixXd>& rhs);
  void backtrackGaussNewtonStep(std::vector<Eigen::MatrixXd>& x, const std::vector<Eigen::Vector3d>& targetDelta);
  void addQuadratic(const Coef* k, int n, double w, BlockBandedMatrix& A, std::vector<Eigen::MatrixXd>& rhs, bool addMatrix, bool fixedToRhs, const double* target, int coordMask);
  double* pos(int node, int v) { return &pos_[(size_t(node) * M_ + v) * 3]; }
  const double* pos(int node, int v) const { return &pos_[(size_t(node) * M_ + v) * 3]; }
  int var(int node, int v) const { return var_[size_t(node) * M_ + v]; }
  double morphedScale(double s, double mu) const { return 1.0 + mu * (s - 1.0); }

  SolveContext ctx_;
  std::vector<Node> nodes_;
  int M_ = 0;                        // mesh vertices (scene + ground)
  int V_ = 0;                        // scene vertices
  std::vector<double> pos_;          // nodes * M * 3 current positions
  std::vector<int> var_;             // nodes * M: index within the node's block, -1 if fixed
  std::vector<int> nodeBlock_;       // node -> block (-1 for fixed nodes)
  std::vector<int> blockNode_;       // block -> node
  std::vector<int> blockSize_;
  std::shared_ptr<const ConstantSystem> system_;  // constant part of the normal matrix, factorised
  BlockBandedMatrix scratch_;        // unused matrix argument while only right-hand sides are built
  std::vector<Eigen::MatrixXd> rhs0_;  // constant part of the right-hand side (3 columns)
  struct ActivePair { int pair; double u, v; };
  std::vector<std::vector<ActivePair>> activePairs_;  // per block: capsule pairs once found colliding
  std::vector<std::vector<int>> activeBalance_;       // per block: characters once found off balance
  BlockBandedCholesky cy_, cxz_;                      // factors of A0 + extra terms
  int factoredTerms_ = -1;
  std::vector<Eigen::Array3d> boxLo_, boxHi_;         // capsule boxes of the block being scanned
  bool xzSeparate_ = false;
  std::vector<Eigen::Quaterniond> rotation_;   // per block and mesh vertex: fitted neighbourhood rotation
  std::vector<Extra> extra_;                   // this iteration's capsule and balance terms
  std::unordered_map<int64_t, int> zColumn_;     // term key -> its column of z_
  std::vector<Eigen::MatrixXd> z_;             // per block: A0^-1 u of every term seen so far
  // Gauss-Newton: this iteration's direction-linearised terms, w (n . sum c x - target)^2
  struct Directional { Coef coefs[4]; int count; double w; Eigen::Vector3d n; };
  std::vector<Directional> directional_;
  BlockBandedMatrix gnMatrix_;                 // the 3n-block Gauss-Newton normal matrix
  BlockBandedCholesky gnFactors_;
  bool cancelled_ = false;
  std::chrono::steady_clock::time_point setUp_ = std::chrono::steady_clock::now();  // before the constructor body runs
};

}  // namespace duet

// Duet solver - one energy term of the spacetime objective, and what it hands the solvers.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Every term is a weighted sum of squares of residuals of the positions. A term owns all of
// itself: its formula and units (its file's header comment), its weight (read from the settings
// when it is made), its share of the constant normal matrix, its per-iteration targets (the
// local step's projection), its energy, and its linearisation for Gauss-Newton. SpacetimeProblem
// (spacetime_problem.h) only composes the terms of the table (term_table.h).
//
// The local-global view: a term w |J x - p(x)|^2 whose projection p is fixed in the local step
// is quadratic in x; its J^T J goes into the constant matrix (or, for terms that come and go,
// into `extra`), its J^T p into the right-hand side. At the current x its gradient is that of
// the true energy (2 J^T r), which the tests check against finite differences.
// Gauss-Newton linearises a distance term w (|d| - l)^2 along d's direction n instead:
// w (n . d - l)^2 = w |d - l n|^2 - w |P d|^2 with P = I - n n^T, so a term adds the same
// local-global parts plus a `Directional` entry and spacetime_gauss_newton.cpp subtracts P.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "solver/problem_state.h"

namespace duet {

// A quadratic term beyond the constant matrix: w |sum c x - target|^2 on the masked coordinates
// (capsule pairs, balance). Its coefficients stay fixed while it is active, so the Woodbury
// solve keeps its column of A0^-1 U under key (unique per term and block).
struct Extra {
  std::vector<Coef> coefs;
  double w;
  int mask;
  int64_t key;
};

// A distance term linearised along n for Gauss-Newton: w (n . sum c x - target)^2. Up to 10
// coefficients: a capsule point (2) against a point of a prop's box (its 8 corners).
constexpr int kMaxDirectionalCoefs = 10;
struct Directional {
  Coef coefs[kMaxDirectionalCoefs];
  int count;
  double w;
  Eigen::Vector3d n;
};

// What a local step produces: the right-hand side (starting from the constant one), this
// iteration's extra terms, and (Gauss-Newton only) the direction-linearised terms.
struct LocalStep {
  int iteration = 0;   // 0-based
  double mu = 1.0;     // morph: 0 reference body, 1 scaled body
  NormalEquations eq;  // rhs only: the matrix is constant
  std::vector<Extra>* extra = nullptr;
  std::vector<Directional>* directional = nullptr;  // null: local-global
  int activeCollisions = 0, activeBalance = 0;      // for the statistics
  // A term may leave here its energy at the positions the step read, with the targets it has
  // just made (NaN: not given): the Anderson safeguard reads it right after the step, where the
  // term would otherwise go over its rows a second time. Reset before each term's step.
  double energyHere = std::numeric_limits<double>::quiet_NaN();

  double morphed(double scale) const { return 1.0 + mu * (scale - 1.0); }
  // Gauss-Newton's entry, made by make() only when the solve is Gauss-Newton: a local-global step
  // would otherwise build (and zero) one for every bone and contact of every iteration
  template <class Make>
  void linearise(Make&& make) const {
    if (directional) directional->push_back(make());
  }
};

// Which sums a term's energy is part of (the reported objective, Gauss-Newton's backtracking
// and the Anderson safeguard; or only the safeguard).
enum class EnergyUse {
  Objective,  // the reported objective, backtracking and the safeguard
  Safeguard,  // active-set terms: they come and go, so only the safeguard at its own local step
};

inline void appendNumber(std::string& key, double v) { key.append(reinterpret_cast<const char*>(&v), sizeof v); }

class Term {
 public:
  virtual ~Term() = default;
  // What the constant part depends on besides the nodes (weights, edits): the cache key.
  virtual void appendKey(const ProblemState& s, std::string& key) const {
    (void)s;
    (void)key;
  }
  // The constant matrix (when eq.A is set) and the constant right-hand side.
  virtual void addConstant(const ProblemState& s, NormalEquations& eq) const {
    (void)s;
    (void)eq;
  }
  // This iteration's targets at the current positions.
  virtual void localStep(const ProblemState& s, LocalStep& step) {
    (void)s;
    (void)step;
  }
  // The energy at the current positions with this iteration's targets (metres^2 x weight).
  virtual double energy(const ProblemState& s) const = 0;
};

// A term scaled by one weight of the settings (Weights, from core/solver/settings-schema.js):
// it holds the weight, and the constant part it builds depends on it (the cache key).
class WeightedTerm : public Term {
 public:
  explicit WeightedTerm(double w) : w_(w) {}
  void appendKey(const ProblemState&, std::string& key) const override { appendNumber(key, w_); }

 protected:
  double w_;
};

}  // namespace duet

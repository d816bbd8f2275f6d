// Duet solver - the measures of props and of balance (issue 18; the paper's section 6.4).
// SPDX-License-Identifier: GPL-3.0-or-later
//
// contactChangeMm     pairs (prop point, body vertex) closer than kPropContactRadius in the
//                     reference frame: mean | |p_a - p_b| - |r_a - r_b| | over pairs and frames (mm)
// penetrationMaxMm    deepest capsule-prop overlap r - d (geometry/prop_shape.h: hull or box) of a body bone into a
//                     prop, scaled radii; referencePenetrationMaxMm: the input's, unscaled radii (mm)
// fixedDisplacementMaxMm  largest |p - r| of a fixed prop's point (mm)
// rigidityMaxPct      moving props: largest | |p_a - p_b| - k |r_a - r_b| | / (k |r_a - r_b|) over
//                     point pairs and frames, k the prop's scale (%)
// balance             per body and frame with a planted foot: the distance of the ground projection
//                     of its centre of gravity (Preprocessed::massWeights) from its support polygon
//                     (the planted contacts, kFootHalfWidth around each; terms/balance_term.h; and
//                     the vertices resting on a fixed prop, solver/prop_support.h); the
//                     share of those frames within kBalanceToleranceMm, and the worst distance (mm)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "solver/preprocess.h"
#include "solver/targets.h"
#include "solver/types.h"

namespace duet {

constexpr double kPropContactRadius = 0.15;  // metres
constexpr double kBalanceToleranceMm = 1.0;

struct PropMetrics {
  int contactPairs = 0;
  double contactChangeMm = 0;
  double penetrationMaxMm = 0, referencePenetrationMaxMm = 0;
  double fixedDisplacementMaxMm = 0;
  double rigidityMaxPct = 0;
};

struct BalanceMetrics {
  int frames = 0;  // body-frames with support
  double supportedShare = 1;
  double worstMm = 0;
};

PropMetrics measureProps(const SceneInput& scene, const Targets& targets, const double* positions);
BalanceMetrics measureBalance(const SceneInput& scene, const Preprocessed& pre, const Targets& targets,
                              const double* positions);
// measureBalance of each motion (the result, the naive retarget, the input) in one pass: each
// frame's planted contacts and resting vertices (from the targets and the reference) found once
std::vector<BalanceMetrics> measureBalances(const SceneInput& scene, const Preprocessed& pre, const Targets& targets,
                                            const std::vector<const double*>& motions);

// A run's prop measures (the result's and the naive retarget's, when the scene has props) and
// balance measures (the result's, the naive retarget's, the input's).
struct PropReport {
  std::vector<PropMetrics> props;
  std::vector<BalanceMetrics> balance;
};
// The input's balance, kept with the planted flags it was measured under: they come from the
// scene's plants, so its re-solves meet the same flags and reuse it (its support polygons are a
// third of the measures' work, spade's hull of every planted body and frame).
struct InputBalance {
  std::vector<uint8_t> planted;
  BalanceMetrics balance;
  bool known = false;
};
// input: the scene's InputBalance, measured here when unknown or made under other flags (null:
// measured every time). Props and balance list the result, the naive retarget (unless withNaive
// is false: the caller has its measures, naive_measures.h) and the input (balance only).
PropReport measurePropReport(const SceneInput& scene, const Preprocessed& pre, const Targets& targets,
                             const double* positions, InputBalance* input = nullptr, bool withNaive = true);

// The report with "props":{"result":..,"naive":..} (when the scene has props) and
// "balance":{"result":..,"naive":..,"input":..} added as its last fields.
std::string withPropMeasures(const std::string& report, const SceneInput& scene, const PropReport& measures);

}  // namespace duet

// Duet solver - the naive retarget's measures, kept across a scene's runs.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The naive retarget (targets.h) is the scene scaled by the settings' character and segment
// scales, and its measures read nothing else of a run but the targets those scales make (bone
// lengths and radii, vertex and contact scales) and the planted flags. A re-solve at the same
// scales (a drag, an edit, a weight) meets the same naive motion, so its measures are kept with
// what they were made under and reused: they were a third of a re-solve's measures (22_17: 11.5
// -> 7.5 ms natively; on a long take every frame's capsule, support-polygon and Laplacian pass).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "solver/metrics.h"
#include "solver/prop_metrics.h"
#include "solver/targets.h"
#include "solver/types.h"

namespace duet {

struct NaiveMeasures {
  Metrics metrics;
  BalanceMetrics balance;
  std::vector<PropMetrics> props;  // empty for a scene without props

  // True when these were made under st's scales and targets equal to tg's in everything the
  // measures read.
  bool madeUnder(const Settings& st, const Targets& tg) const;
  // Keeps the measures with what they were made under.
  void keep(const Settings& st, const Targets& tg, const Metrics& m, const BalanceMetrics& b,
            std::vector<PropMetrics> p);

 private:
  bool known_ = false;
  std::vector<double> scale_;
  std::vector<std::array<double, kSegmentCount>> segmentScale_;
  std::vector<double> boneLength_, boneRadius_, vertexScale_, contactScale_;
  std::vector<uint8_t> planted_;
};

}  // namespace duet

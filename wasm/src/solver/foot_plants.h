// Duet solver - planted-foot detection from the reference motion.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A contact vertex (a foot's ankle or toe) is planted in frame i when it is low and slow:
//   height(i) - minHeight <= heightTolerance   (metres above its lowest point in the clip)
//   |p(i+1) - p(i-1)| / (2 dt) <= speedLimit   (metres per second)
// Phases shorter than minFrames are dropped and gaps of at most maxGapFrames are filled, so
// mocap jitter does not chop a plant in pieces. Planted vertices become hard constraints.
#pragma once

#include <utility>
#include <vector>

#include "solver/types.h"

namespace duet {

struct PlantDetection {
  double heightTolerance = 0.05;
  double speedLimit = 0.35;
  double minSeconds = 0.1;
  double maxGapSeconds = 0.07;
};

// Inclusive frame ranges [first, last] during which vertex v is planted, for every contact
// vertex of every foot; index by vertex (empty for vertices that are not contacts).
std::vector<std::vector<std::pair<int, int>>> detectPlants(const SceneInput& scene,
                                                           const PlantDetection& options = {});

}  // namespace duet

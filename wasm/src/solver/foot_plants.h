// Duet solver - planted-foot detection from the reference motion.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A contact vertex (a foot's ankle or toe) is planted in frame i when it is low and slow:
//   height(i) - minHeight <= heightTolerance   (metres above its lowest point in the clip)
//   |p(i+1) - p(i-1)| / (2 dt) <= speedLimit   (metres per second)
// and a phase lasts while the vertex stays within driftTolerance (metres, 3D) of where the phase
// began: a plant holds the input's own foot, so it must really be still (a foot sliding at
// 0.3 m/s, under the old limit of 0.35, was planted and its slide pinned).
// Phases shorter than minFrames are dropped and gaps of at most maxGapFrames in which the vertex
// stays slow are filled (height jitter does not chop a plant in pieces; a frame that moves never
// joins one), so the reference speed inside every phase is at most speedLimit. Planted vertices
// become hard constraints.
#pragma once

#include <utility>
#include <vector>

#include "solver/types.h"

namespace duet {

struct PlantDetection {
  double heightTolerance = 0.05;
  double speedLimit = 0.15;
  double driftTolerance = 0.015;
  double minSeconds = 0.1;
  double maxGapSeconds = 0.07;
};

// Inclusive frame ranges [first, last] during which vertex v is planted, for every contact
// vertex of every foot; index by vertex (empty for vertices that are not contacts).
std::vector<std::vector<std::pair<int, int>>> detectPlants(const SceneInput& scene,
                                                           const PlantDetection& options = {});

}  // namespace duet

// Duet solver - capsule geometry for collision constraints.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A capsule is the set of points within radius r of segment [a, b]. Two capsules overlap when
// the distance between their closest points is below r1 + r2. closestSegmentPoints returns
// the parameters (u, v) in [0, 1] of the closest points a + u (b - a) and c + v (d - c).
#pragma once

#include <Eigen/Core>

namespace duet {

struct SegmentClosest {
  double u = 0, v = 0;
  double distance = 0;
};

SegmentClosest closestSegmentPoints(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                    const Eigen::Vector3d& d);

// Axis-aligned boxes of the two capsules overlap (the broad phase).
bool capsuleBoxesOverlap(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra, const Eigen::Vector3d& c,
                         const Eigen::Vector3d& d, double rc);

}  // namespace duet

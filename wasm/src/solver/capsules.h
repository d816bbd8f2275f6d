// Duet solver - capsule geometry for collision constraints.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A capsule is the set of points within radius r of segment [a, b]. Two capsules overlap when
// the distance between their closest points is below r1 + r2. closestSegmentPoints returns
// the parameters (u, v) in [0, 1] of the closest points a + u (b - a) and c + v (d - c).
#pragma once

#include <vector>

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

// The broad phase of many capsules at once: appends to pairs pairOf[i * n + j] for every two
// boxes [lo, hi] (n of them) that overlap on all three axes, closed intervals (the pairs a test
// of each pair keeps), in no particular order, by a sweep over x in order of lo.x; pairOf holds
// -1 for pairs not asked about. order: the boxes' order of the last call, sorted again from
// there (consecutive frames keep it nearly sorted). A box that is not finite (or has lo > hi)
// has no order to sweep in: returns false, nothing appended, and the caller tests every pair.
bool overlappingBoxPairs(const std::vector<Eigen::Array3d>& lo, const std::vector<Eigen::Array3d>& hi,
                         const std::vector<int>& pairOf, std::vector<int>& pairs, std::vector<int>& order);

}  // namespace duet

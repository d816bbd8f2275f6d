// Duet solver - capsule geometry for collision constraints.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// A capsule is the set of points within radius r of segment [a, b]. Two capsules overlap when
// the distance between their closest points is below r1 + r2. closestSegmentPoints returns
// the parameters (u, v) in [0, 1] of the closest points a + u (b - a) and c + v (d - c).
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "solver/types.h"

namespace duet {

struct SegmentClosest {
  double u = 0, v = 0;
  double distance = 0;
};

SegmentClosest closestSegmentPoints(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                    const Eigen::Vector3d& d);

// Each bone's capsule box in one frame, [min(a, b) - r, max(a, b) + r] on every axis (metres):
// frame holds the frame's vertex positions (3 a vertex), radius[i] is bone i's radius.
void capsuleBoxes(const std::vector<Bone>& bones, const double* frame, const std::vector<double>& radius,
                  std::vector<Eigen::Array3d>& lo, std::vector<Eigen::Array3d>& hi);

// Boxes [loA, hiA] and [loB, hiB] overlap on all three axes (closed intervals).
inline bool boxesOverlap(const Eigen::Array3d& loA, const Eigen::Array3d& hiA, const Eigen::Array3d& loB,
                         const Eigen::Array3d& hiB) {
  return !((hiA < loB).any() || (hiB < loA).any());
}

// The table overlappingBoxPairs reads: entry i * n + j (and j * n + i) is k for pairs[k] = (i, j),
// -1 for bones not paired.
std::vector<int> pairIndex(int n, const std::vector<std::pair<int, int>>& pairs);

// The broad phase of many capsules at once: appends to pairs pairOf[i * n + j] for every two
// boxes [lo, hi] (n of them) that overlap on all three axes, closed intervals (the pairs a test
// of each pair keeps), in no particular order; pairOf holds -1 for pairs not asked about. A sweep
// along the axis where the boxes crowd least (their summed extent over their span), in order of lo
// there; order: the boxes' order of the last call, sorted again from there (consecutive frames keep
// it nearly sorted). Boxes that are not finite (or have lo > hi) have no
// order to sweep in: then each asked pair is tested.
void overlappingBoxPairs(const std::vector<Eigen::Array3d>& lo, const std::vector<Eigen::Array3d>& hi,
                         const std::vector<int>& pairOf, std::vector<int>& pairs, std::vector<int>& order);

// The broad phase of one frame's boxes across iterations (a Verlet list): the pairs whose boxes,
// grown by kGrow on every side, overlapped at the last sweep. While no box bound has moved by more
// than kGrow / 2 since, every pair that overlaps now is among them, and a box test of each appends
// exactly the pairs overlappingBoxPairs appends (in another order); else it sweeps again. Local-global
// iterations move a body by millimetres, so most calls skip the sweep. One per frame and problem.
class BoxPairCache {
 public:
  // pairBones[k]: the two boxes (bones) of pair k, as pairOf indexes them
  void overlapping(const std::vector<Eigen::Array3d>& lo, const std::vector<Eigen::Array3d>& hi,
                   const std::vector<int>& pairOf, const std::vector<std::pair<int, int>>& pairBones,
                   std::vector<int>& pairs, std::vector<int>& order);
  int sweeps() const { return sweeps_; }  // calls that swept

 private:
  static constexpr double kGrow = 0.02;  // metres (0.005, 0.01 and 0.04 cost more on 22_17)
  int sweeps_ = 0;
  std::vector<Eigen::Array3d> lo_, hi_;  // the boxes at the last sweep
  std::vector<int> candidates_;          // the pairs the grown boxes gave
};

// The pairs of bones of different characters among pairs (bone indices).
std::vector<std::pair<int, int>> interCharacterPairs(const std::vector<Bone>& bones,
                                                     const std::vector<std::pair<int, int>>& pairs);

// The broad phase of a list of capsule pairs, frame after frame: each bone's box in the frame
// (capsuleBoxes), then a box test of each pair. A pair whose boxes are apart is apart by more than
// its radius sum, so a test of the pair's distance against anything up to that sum only needs the
// pairs given. For lists far sparser than all bones' pairs (those of different characters):
// there a test of each pair costs less than overlappingBoxPairs' sweep, which serves the capsule
// term's list of nearly all pairs (callgrind, 22_17). One per thread (its boxes are scratch).
class CapsulePairBoxes {
 public:
  explicit CapsulePairBoxes(std::vector<std::pair<int, int>> pairs) : pairs_(std::move(pairs)) {}
  const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }
  // indices into pairs() in ascending order; frame holds the frame's vertex positions (3 a
  // vertex), radius[i] is bone i's radius (metres)
  const std::vector<int>& overlapping(const std::vector<Bone>& bones, const double* frame,
                                      const std::vector<double>& radius);

 private:
  std::vector<std::pair<int, int>> pairs_;
  std::vector<int> hits_;
  std::vector<Eigen::Array3d> lo_, hi_;
};

}  // namespace duet

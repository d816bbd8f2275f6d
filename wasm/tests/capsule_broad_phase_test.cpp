// The capsules' broad phase (overlappingBoxPairs) against the test of each pair it replaces.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "solver/capsules.h"

using namespace duet;

namespace {

bool overlapOnEveryAxis(const Eigen::Array3d& loA, const Eigen::Array3d& hiA, const Eigen::Array3d& loB,
                        const Eigen::Array3d& hiB) {
  return !((hiA < loB).any() || (hiB < loA).any());
}

// every pair but neighbours (i, i + 1), as the capsule pairs skip bones that share a joint
std::vector<int> pairTable(int n, std::vector<std::pair<int, int>>& pairs) {
  std::vector<int> pairOf(size_t(n) * n, -1);
  for (int i = 0; i < n; i++)
    for (int j = i + 2; j < n; j++) {
      pairOf[size_t(i) * n + j] = pairOf[size_t(j) * n + i] = int(pairs.size());
      pairs.push_back({i, j});
    }
  return pairOf;
}

}  // namespace

TEST(CapsuleBroadPhase, FindsTheSamePairsAsTestingEachPair) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> at(-1, 1), size(0, 0.4);
  const int n = 40;
  std::vector<std::pair<int, int>> pairs;
  const std::vector<int> pairOf = pairTable(n, pairs);
  std::vector<Eigen::Array3d> lo(n), hi(n);
  std::vector<int> order;
  for (int frame = 0; frame < 50; frame++) {
    for (int i = 0; i < n; i++) {
      // shared and touching faces (closed intervals): some boxes start where others end
      lo[i] = Eigen::Array3d(at(rng), at(rng), at(rng)).round() * 0.25;
      if (i % 3) lo[i] = Eigen::Array3d(at(rng), at(rng), at(rng));
      hi[i] = lo[i] + Eigen::Array3d(size(rng), size(rng), size(rng)).round() * 0.25 * (i % 2) +
              Eigen::Array3d(size(rng), size(rng), size(rng)) * (i % 3 != 0);
    }
    std::vector<int> found;
    overlappingBoxPairs(lo, hi, pairOf, found, order);
    std::sort(found.begin(), found.end());
    std::vector<int> expected;
    for (size_t p = 0; p < pairs.size(); p++)
      if (overlapOnEveryAxis(lo[pairs[p].first], hi[pairs[p].first], lo[pairs[p].second], hi[pairs[p].second]))
        expected.push_back(int(p));
    EXPECT_EQ(found, expected) << "frame " << frame;
    EXPECT_FALSE(expected.empty());
  }
}

TEST(CapsuleBroadPhase, TestsEachPairWhenTheBoxesHaveNoOrder) {
  std::vector<std::pair<int, int>> pairs;
  const std::vector<int> pairOf = pairTable(5, pairs);
  std::vector<Eigen::Array3d> lo(5, Eigen::Array3d::Zero()), hi(5, Eigen::Array3d::Ones());
  lo[4] = Eigen::Array3d(0, 3, 0), hi[4] = Eigen::Array3d(1, 4, 1);  // above the others
  std::vector<int> order;
  auto found = [&]() {
    std::vector<int> out;
    overlappingBoxPairs(lo, hi, pairOf, out, order);
    std::sort(out.begin(), out.end());
    return out;
  };
  auto expected = [&]() {
    std::vector<int> out;
    for (size_t p = 0; p < pairs.size(); p++)
      if (!((hi[pairs[p].first] < lo[pairs[p].second]).any() || (hi[pairs[p].second] < lo[pairs[p].first]).any()))
        out.push_back(int(p));
    return out;
  };
  const std::vector<int> ordered = found();
  EXPECT_EQ(ordered, expected());
  hi[2].y() = std::numeric_limits<double>::quiet_NaN();  // a NaN side is apart from nothing: box 4 too
  EXPECT_EQ(found(), expected());
  EXPECT_GT(found().size(), ordered.size());
  hi[2].y() = 1;
  lo[2].y() = 2;  // above its hi: apart from box 0 along y
  EXPECT_EQ(found(), expected());
  EXPECT_LT(found().size(), ordered.size());
}

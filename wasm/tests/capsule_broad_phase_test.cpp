// The capsules' broad phase (overlappingBoxPairs) against the test of each pair it replaces.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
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

// the pairs whose boxes overlap, by a test of each pair
std::vector<int> pairsOverlapping(const std::vector<Eigen::Array3d>& lo, const std::vector<Eigen::Array3d>& hi,
                                  const std::vector<std::pair<int, int>>& pairs) {
  std::vector<int> out;
  for (size_t p = 0; p < pairs.size(); p++)
    if (overlapOnEveryAxis(lo[pairs[p].first], hi[pairs[p].first], lo[pairs[p].second], hi[pairs[p].second]))
      out.push_back(int(p));
  return out;
}

// the pairs overlappingBoxPairs finds, sorted
std::vector<int> sweptPairs(const std::vector<Eigen::Array3d>& lo, const std::vector<Eigen::Array3d>& hi,
                            const std::vector<int>& pairOf, std::vector<int>& order) {
  std::vector<int> out;
  overlappingBoxPairs(lo, hi, pairOf, out, order);
  std::sort(out.begin(), out.end());
  return out;
}

// frames of n boxes, box(i, frame, lo, hi) making each: the sweep (its order kept from frame to
// frame) finds the pairs a test of each pair finds, some pairs but not all of them
void expectSweepsFindTheOverlappingPairs(int n, int frames,
                                         const std::function<void(int, int, Eigen::Array3d&, Eigen::Array3d&)>& box) {
  std::vector<std::pair<int, int>> pairs;
  const std::vector<int> pairOf = pairTable(n, pairs);
  std::vector<Eigen::Array3d> lo(n), hi(n);
  std::vector<int> order;
  for (int frame = 0; frame < frames; frame++) {
    for (int i = 0; i < n; i++) box(i, frame, lo[i], hi[i]);
    const std::vector<int> expected = pairsOverlapping(lo, hi, pairs);
    EXPECT_EQ(sweptPairs(lo, hi, pairOf, order), expected) << "frame " << frame;
    EXPECT_FALSE(expected.empty());
    EXPECT_LT(expected.size(), pairs.size());
  }
}

}  // namespace

TEST(CapsuleBroadPhase, FindsTheSamePairsAsTestingEachPair) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> at(-1, 1), size(0, 0.4);
  expectSweepsFindTheOverlappingPairs(40, 50, [&](int i, int, Eigen::Array3d& lo, Eigen::Array3d& hi) {
    // shared and touching faces (closed intervals): some boxes start where others end
    lo = Eigen::Array3d(at(rng), at(rng), at(rng)).round() * 0.25;
    if (i % 3) lo = Eigen::Array3d(at(rng), at(rng), at(rng));
    hi = lo + Eigen::Array3d(size(rng), size(rng), size(rng)).round() * 0.25 * (i % 2) +
         Eigen::Array3d(size(rng), size(rng), size(rng)) * (i % 3 != 0);
  });
}

// two rows of boxes side by side, apart along z and crowded along x and y (two people facing each
// other): the sweep runs along z and still finds every pair
TEST(CapsuleBroadPhase, FindsTheSamePairsWhenTheBoxesSpreadAlongOneAxis) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05), size(0.05, 0.6);
  expectSweepsFindTheOverlappingPairs(30, 20, [&](int i, int frame, Eigen::Array3d& lo, Eigen::Array3d& hi) {
    lo = Eigen::Array3d(jitter(rng), jitter(rng), (i % 2) * 0.3 + jitter(rng) + 0.01 * frame);
    hi = lo + Eigen::Array3d(size(rng), size(rng), 0.2 + jitter(rng));
  });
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

// CapsulePairBoxes (the measures' and the separation pass's broad phase over the pairs of
// different characters): it keeps every pair whose capsules overlap, and only pairs whose boxes do.
TEST(CapsuleBroadPhase, PairBoxesKeepEveryOverlappingPairOfDifferentCharacters) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> at(-0.6, 0.6), radius(0.02, 0.12);
  const int bonesPerCharacter = 12, n = 2 * bonesPerCharacter;
  std::vector<Bone> bones(n);
  std::vector<double> r(n);
  std::vector<std::pair<int, int>> all;
  for (int i = 0; i < n; i++) {
    bones[i].a = 2 * i, bones[i].b = 2 * i + 1;  // each bone its own two vertices
    bones[i].character = i / bonesPerCharacter;
    r[i] = radius(rng);
    for (int j = i + 1; j < n; j++) all.push_back({i, j});
  }
  const std::vector<std::pair<int, int>> between = interCharacterPairs(bones, all);
  ASSERT_EQ(between.size(), size_t(bonesPerCharacter * bonesPerCharacter));
  CapsulePairBoxes boxes(between);
  std::vector<double> frame(size_t(2 * n) * 3);
  int overlapping = 0, apart = 0;
  for (int f = 0; f < 40; f++) {
    for (double& x : frame) x = at(rng);
    // each bone of the second character just inside its twin's reach (an axis' width of 0.1 % of
    // their radius sum): a broad phase that cuts its boxes short drops those pairs
    for (int i = 0; i < bonesPerCharacter; i++) {
      const int j = i + bonesPerCharacter, axis = int(rng() % 3);
      const double shift = (rng() % 2 ? 1 : -1) * 0.999 * (r[i] + r[j]);
      for (int e : {0, 1})
        for (int c = 0; c < 3; c++)
          frame[3 * (2 * j + e) + c] = frame[3 * (2 * i + e) + c] + (c == axis ? shift : 0.0);
    }
    const std::vector<int>& kept = boxes.overlapping(bones, frame.data(), r);
    EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
    for (size_t k = 0; k < between.size(); k++) {
      const auto [i, j] = between[k];
      auto v = [&](int q) { return Eigen::Vector3d(frame[3 * q], frame[3 * q + 1], frame[3 * q + 2]); };
      const double d = closestSegmentPoints(v(bones[i].a), v(bones[i].b), v(bones[j].a), v(bones[j].b)).distance;
      const bool isKept = std::binary_search(kept.begin(), kept.end(), int(k));
      if (d < r[i] + r[j]) {
        EXPECT_TRUE(isKept) << "frame " << f << ": overlapping pair " << i << "-" << j << " dropped";
        overlapping++;
      }
      if (!isKept) apart++;
    }
  }
  EXPECT_GT(overlapping, 0);
  EXPECT_GT(apart, 0);  // the boxes rule pairs out
}

// BoxPairCache over iterations: boxes that drift by up to a millimetre (the list kept), jump by
// decimetres (swept again), touch exactly, or turn NaN: the pairs are always the sweep's.
TEST(CapsuleBroadPhase, TheCacheFindsTheSweepsPairsWhileBoxesDriftOrJump) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> at(-1, 1), size(0.05, 0.4), drift(-0.001, 0.001);
  const int n = 30;
  std::vector<std::pair<int, int>> pairs;
  const std::vector<int> pairOf = pairTable(n, pairs);
  std::vector<Eigen::Array3d> lo(n), hi(n);
  for (int i = 0; i < n; i++) {
    lo[i] = Eigen::Array3d(at(rng), at(rng), at(rng));
    hi[i] = lo[i] + Eigen::Array3d(size(rng), size(rng), size(rng));
  }
  BoxPairCache cache;
  std::vector<int> cacheOrder, sweepOrder;
  for (int it = 0; it < 200; it++) {
    const double step = it % 25 == 0 ? 0.1 : 1.0;  // now and then a jump of up to 0.1 m
    for (int i = 0; i < n; i++) {
      const Eigen::Array3d move = step < 1 ? Eigen::Array3d(at(rng), at(rng), at(rng)) * 0.1
                                           : Eigen::Array3d(drift(rng), drift(rng), drift(rng));
      lo[i] += move;
      hi[i] += move;
    }
    if (it == 60) hi[3] = lo[7];                                          // touching corners
    if (it == 120) lo[5].x() = std::numeric_limits<double>::quiet_NaN();  // and back below
    if (it == 121) lo[5].x() = hi[5].x() - 0.1;
    std::vector<int> found, expected;
    cache.overlapping(lo, hi, pairOf, pairs, found, cacheOrder);
    overlappingBoxPairs(lo, hi, pairOf, expected, sweepOrder);
    std::sort(found.begin(), found.end());
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(found, expected) << "iteration " << it;
  }
  // the first call, the eight jumps, the NaN and the drift that outgrew the margin now and then
  EXPECT_LT(cache.sweeps(), 40);
  EXPECT_GE(cache.sweeps(), 10);
}

// Two boxes closing in by a millimetre an iteration, within the cache's margin all along: the
// pair appears at the iteration their faces touch and goes when they part, as the sweep says.
TEST(CapsuleBroadPhase, TheCacheSeesAPairJoinAndPartWithinItsMargin) {
  std::vector<std::pair<int, int>> pairs;
  const std::vector<int> pairOf = pairTable(3, pairs);  // one pair: boxes 0 and 2
  std::vector<Eigen::Array3d> lo = {{0, 0, 0}, {5, 5, 5}, {0.2045, 0, 0}};
  std::vector<Eigen::Array3d> hi = {{0.2, 0.2, 0.2}, {6, 6, 6}, {0.4045, 0.2, 0.2}};
  BoxPairCache cache;
  std::vector<int> order;
  std::vector<int> seen;
  for (int it = 0; it < 18; it++) {
    const double dx = it < 9 ? -0.001 : 0.001;
    lo[2].x() += dx;
    hi[2].x() += dx;
    std::vector<int> found;
    cache.overlapping(lo, hi, pairOf, pairs, found, order);
    const bool overlapping = lo[2].x() <= hi[0].x();
    EXPECT_EQ(found.size(), overlapping ? 1u : 0u) << "iteration " << it << ", gap " << lo[2].x() - hi[0].x();
    seen.push_back(int(found.size()));
  }
  EXPECT_EQ(cache.sweeps(), 1);
  EXPECT_NE(std::count(seen.begin(), seen.end(), 1), 0);
  EXPECT_NE(std::count(seen.begin(), seen.end(), 0), 0);
}

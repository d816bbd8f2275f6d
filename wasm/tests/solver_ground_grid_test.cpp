// The ground points of each frame (preprocess.h, groundGrid): one grid over a take no longer than
// the window, a grid that follows the characters over a longer one, so that a frame of a long
// take meets the same interaction mesh as the same motion cut out around it.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "solver/preprocess.h"
#include "solver_fixture.h"

using namespace duet;

namespace {
constexpr int kGrid = kGroundPoints * 3;

// the fixture's pair, both walking along z at `speed` m/s
SceneInput walkingScene(int frames, double speed) {
  SceneInput s = fixture::twoCharacterScene(frames);
  for (int f = 0; f < frames; f++)
    for (int v = 0; v < s.vertices; v++) s.positions[(size_t(f) * s.vertices + v) * 3 + 2] += speed * f / s.fps;
  return s;
}

// frames [first, last] of s as a take of their own
SceneInput cut(const SceneInput& s, int first, int last) {
  SceneInput c = s;
  c.frames = last - first + 1;
  c.positions.assign(s.positions.begin() + size_t(first) * s.vertices * 3,
                     s.positions.begin() + size_t(last + 1) * s.vertices * 3);
  return c;
}
}  // namespace

TEST(GroundGrid, ATakeWithinTheWindowHasOneGridOverAllOfIt) {
  const SceneInput s = walkingScene(int(kGroundWindowSeconds * 30), 1.0);  // 10 s, 10 m
  const std::vector<double> g = groundGrid(s);
  ASSERT_EQ(g.size(), size_t(s.frames) * kGrid);
  double lo = 1e30, hi = -1e30;
  for (int f = 0; f < s.frames; f++)
    for (const CharacterInfo& ch : s.characters) {
      lo = std::min(lo, s.positions[(size_t(f) * s.vertices + ch.root) * 3 + 2]);
      hi = std::max(hi, s.positions[(size_t(f) * s.vertices + ch.root) * 3 + 2]);
    }
  for (int f = 0; f < s.frames; f++)
    for (int k = 0; k < kGrid; k++) EXPECT_EQ(g[size_t(f) * kGrid + k], g[k]) << "frame " << f;
  // z of the grid's first row and last row: the roots' extent, 0.5 m beyond it
  EXPECT_NEAR(g[2], lo - 0.5, 1e-12);
  EXPECT_NEAR(g[kGrid - 1], hi + 0.5, 1e-12);
}

TEST(GroundGrid, ALongTakesGridCoversOnlyTheWindowAroundEachFrame) {
  const SceneInput s = walkingScene(60 * 30, 1.0);  // 60 s, 60 m
  const std::vector<double> g = groundGrid(s);
  const int H = int(std::lround(kGroundWindowSeconds * s.fps));
  for (int f : {0, 150, 900, 1500, 1799}) {
    double lo = 1e30, hi = -1e30;
    for (int t = std::max(0, f - H); t <= std::min(s.frames - 1, f + H); t++)
      for (const CharacterInfo& ch : s.characters) {
        lo = std::min(lo, s.positions[(size_t(t) * s.vertices + ch.root) * 3 + 2]);
        hi = std::max(hi, s.positions[(size_t(t) * s.vertices + ch.root) * 3 + 2]);
      }
    const double* grid = &g[size_t(f) * kGrid];
    EXPECT_NEAR(grid[2], lo - 0.5, 1e-12) << "frame " << f;
    EXPECT_NEAR(grid[kGrid - 1], hi + 0.5, 1e-12) << "frame " << f;
    // at most 21 m of floor (20 s of walking and the margins), not the take's 61 m
    EXPECT_LT(grid[kGrid - 1] - grid[2], 22.0) << "frame " << f;
  }
}

TEST(GroundGrid, AFrameOfALongTakeMeetsTheMeshOfTheMotionAroundIt) {
  const SceneInput s = walkingScene(60 * 30, 1.0);
  const int H = int(std::lround(kGroundWindowSeconds * s.fps));
  const Preprocessed whole = preprocess(s, true);
  for (int f : {H, 900, s.frames - 1 - H}) {
    // the cut's middle frame sees all of the cut: the same window as frame f of the take
    const SceneInput part = cut(s, f - H, f + H);
    const Preprocessed alone = preprocess(part, true);
    ASSERT_EQ(whole.groundCount, alone.groundCount);
    for (int k = 0; k < whole.groundCount * 3; k++) EXPECT_EQ(whole.groundAt(f)[k], alone.groundAt(H)[k]);
    ASSERT_EQ(whole.meshes.edgeCount(f), alone.meshes.edgeCount(H)) << "frame " << f;
    EXPECT_TRUE(
        std::equal(whole.meshes.ends(f), whole.meshes.ends(f) + 2 * whole.meshes.edgeCount(f), alone.meshes.ends(H)))
        << "frame " << f;
  }
}

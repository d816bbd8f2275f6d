// MR's separation pass (solver/separation.h): a rig whose longer, fatter arms reach into the
// partner leaves overlap past the capsule term's allowance after Lv1 at the engine's collision
// weight; the pass re-solves only those frames and brings it down by more than 10x, and with
// separationIterations 0 (the default) it does nothing.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>

#include "solver/retarget.h"
#include "solver/separation.h"
#include "solver_fixture.h"

using namespace duet;

namespace {
// the fixture with both performers on a rig: the reaching left arms longer, every capsule fatter
// than the capture's; from frame 20 the second performer steps back out of reach
SceneInput longArmedRigs() {
  SceneInput s = fixture::twoCharacterScene(60);
  for (int f = 20; f < s.frames; f++)
    for (int v = 17; v < s.vertices; v++)
      s.positions[(size_t(f) * s.vertices + v) * 3 + 2] += std::min(0.8, 0.04 * (f - 20));
  for (Bone& b : s.bones) {
    b.captureRadius = b.radius;
    b.radius *= 1.4;
    const int local = b.b % 17;
    if (local == 6 || local == 7) b.lengthScale = 1.2;
  }
  return s;
}

double deepestExcess(const Retargeter& r, const SceneInput& s, const Settings& st, const std::vector<double>& p) {
  const Targets tg = makeTargets(s, r.preprocessed(), st);
  const std::vector<double> e = separationExcess(SolveContext{&s, &r.preprocessed(), &st, &tg, nullptr}, p.data());
  return *std::max_element(e.begin(), e.end());
}
}  // namespace

TEST(Separation, ReSolvesTheFramesStillOverlappingAndOnlyThose) {
  const SceneInput s = longArmedRigs();
  Retargeter r(s);
  Settings off;
  off.scale = {1.0, 1.0};
  Settings on = off;
  on.separationIterations = 30;
  const RetargetResult a = r.run(off), b = r.run(on);
  const double before = deepestExcess(r, s, off, a.positions), after = deepestExcess(r, s, on, b.positions);
  EXPECT_EQ(a.separationRuns, 0) << "off by default";
  EXPECT_GT(before, 0.002) << "metres: the long arms overlap after Lv1 at collision 5";
  EXPECT_GT(b.separationRuns, 0);
  // the fixture's hands hold a contact into the fatter capsules: 26 mm to 1.4 (CMU takes: under 1 mm)
  EXPECT_LT(after, 0.1 * before) << "metres";
  EXPECT_LT(after, 0.002) << "metres, was " << before;
  // frames with no overlap in a's result and away from any are the same in both
  const Targets tg = makeTargets(s, r.preprocessed(), off);
  const std::vector<double> e =
      separationExcess(SolveContext{&s, &r.preprocessed(), &off, &tg, nullptr}, a.positions.data());
  const size_t frameSize = size_t(s.vertices) * 3;
  int untouched = 0;
  for (int f = 0; f < s.frames; f++) {
    bool near = false;
    for (int g = std::max(0, f - 6); g <= std::min(s.frames - 1, f + 6); g++) near = near || e[g] > 0.0005;
    if (near) continue;
    untouched++;
    for (size_t q = 0; q < frameSize; q++) ASSERT_EQ(a.positions[f * frameSize + q], b.positions[f * frameSize + q]);
  }
  std::printf("separation: deepest excess %.2f -> %.2f mm, %d runs, %d frames untouched\n", before * 1000,
              after * 1000, b.separationRuns, untouched);
}

// MR's Gauss-Newton window polish (solver/polish.h) through Retargeter::run, the engine's entry
// for the CLI and the browser worker; and the capsule term's rule that limbs the input has
// overlapping are not pushed apart (terms/capsule_term.cpp).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include "solver/capsules.h"
#include "solver/metrics.h"
#include "solver/polish.h"
#include "solver/retarget.h"
#include "solver/spacetime_problem.h"
#include "solver_fixture.h"

using namespace duet;

namespace {

Settings mrScaled(int polishIterations) {
  Settings st;
  st.method = Method::MR;
  st.scale = {1.3, 0.8};
  st.boneErrorBar = 0.002;
  st.lv0MaxIterations = 0;
  st.polishIterations = polishIterations;
  return st;
}

// The fixture with every capsule 25 cm thick: the reaching arm's capsules overlap the partner's.
SceneInput fatScene() {
  SceneInput s = fixture::twoCharacterScene(60);
  for (Bone& b : s.bones) b.radius = 0.25;
  return s;
}

int inputOverlaps(const SceneInput& s, const Preprocessed& pre) {
  int n = 0;
  for (int f = 0; f < s.frames; f++)
    for (auto [i, j] : pre.capsulePairs) {
      auto at = [&](int v) { return Eigen::Vector3d(&s.positions[(size_t(f) * s.vertices + v) * 3]); };
      const Bone &P = s.bones[i], &Q = s.bones[j];
      n += closestSegmentPoints(at(P.a), at(P.b), at(Q.a), at(Q.b)).distance < P.radius + Q.radius;
    }
  return n;
}

}  // namespace

TEST(Polish, WindowsAboveTheBarArePolishedAndTheBoneErrorFalls) {
  Retargeter r(fixture::twoCharacterScene(90));
  const Settings off = mrScaled(0), on = mrScaled(2);
  const RetargetResult a = r.run(off), b = r.run(on);
  EXPECT_EQ(a.windowsAbovePolishBar, 0);
  EXPECT_EQ(a.windowsPolished, 0);
  const Targets tg = makeTargets(r.scene(), r.preprocessed(), on);
  const double bar = polishBarPct(on, tg);
  EXPECT_NEAR(bar, 100 * 0.002 * 0.3, 1e-9);
  int above = 0;
  for (auto [k0, k1] : a.windows) above += boneErrorPctOf(r.scene(), tg, a.positions.data(), k0, k1) > bar;
  ASSERT_GT(above, 0) << "the case must have windows above the bar";
  EXPECT_EQ(b.windowsAbovePolishBar, above);
  EXPECT_GT(b.windowsPolished, 0);
  const double before = measure(r.scene(), r.preprocessed(), tg, a.positions.data()).boneErrorPct;
  const double after = measure(r.scene(), r.preprocessed(), tg, b.positions.data()).boneErrorPct;
  EXPECT_LT(after, before) << before << " -> " << after;
  // the polish runs the even windows, then the odd ones, in parallel: the result is the same
  Settings two = on;
  two.threads = 2;
  const RetargetResult c = r.run(two);
  ASSERT_EQ(c.positions.size(), b.positions.size());
  for (size_t i = 0; i < c.positions.size(); i++) ASSERT_EQ(c.positions[i], b.positions[i]) << i;
}

TEST(Polish, NoWindowIsPolishedAtTheInputsScale) {
  Retargeter r(fixture::twoCharacterScene(60));
  Settings st = mrScaled(2);
  st.scale = {1.0, 1.0};
  const RetargetResult res = r.run(st);
  EXPECT_EQ(res.windowsAbovePolishBar, 0);
}

// The most a pair the input has overlapping (closer than r1 + r2) ends farther apart than in
// the input, over all frames (metres).
double pushedApart(const SceneInput& s, const Preprocessed& pre, const std::vector<double>& x) {
  double worst = 0;
  for (int f = 0; f < s.frames; f++)
    for (auto [i, j] : pre.capsulePairs) {
      auto in = [&](int v) { return Eigen::Vector3d(&s.positions[(size_t(f) * s.vertices + v) * 3]); };
      auto out = [&](int v) { return Eigen::Vector3d(&x[(size_t(f) * s.vertices + v) * 3]); };
      const Bone &P = s.bones[i], &Q = s.bones[j];
      const double dref = closestSegmentPoints(in(P.a), in(P.b), in(Q.a), in(Q.b)).distance;
      if (dref >= P.radius + Q.radius) continue;
      worst = std::max(worst, closestSegmentPoints(out(P.a), out(P.b), out(Q.a), out(Q.b)).distance - dref);
    }
  return worst;
}

// Capsules the input has overlapping at a frame are held to the input's distance, not pushed
// out to r1 + r2 (here over 20 cm farther): with the capsule term they end no farther apart
// than without it.
TEST(Capsules, OverlapTheInputHasIsNotPushedApart) {
  const SceneInput s = fatScene();
  Retargeter r(s);
  ASSERT_GT(inputOverlaps(s, r.preprocessed()), 100) << "the fixture must overlap in the input";
  Settings st;
  st.scale = {1.0, 1.0};  // scaled, a pair's solved distance is the scaled pose's, not the input's
  const RetargetResult on = r.run(st);
  st.collisions = false;
  const RetargetResult off = r.run(st);
  const double a = pushedApart(s, r.preprocessed(), on.positions), b = pushedApart(s, r.preprocessed(), off.positions);
  EXPECT_LT(a, b + 1e-3) << "with capsules " << a << " m, without " << b << " m";
  // what holding every pair at r1 + r2 would ask: the input's deepest overlap
  double deepest = 0;
  for (int f = 0; f < s.frames; f++)
    for (auto [i, j] : r.preprocessed().capsulePairs) {
      auto in = [&](int v) { return Eigen::Vector3d(&s.positions[(size_t(f) * s.vertices + v) * 3]); };
      const Bone &P = s.bones[i], &Q = s.bones[j];
      deepest =
          std::max(deepest, P.radius + Q.radius - closestSegmentPoints(in(P.a), in(P.b), in(Q.a), in(Q.b)).distance);
    }
  EXPECT_GT(deepest, 0.2);
  EXPECT_LT(a, 0.1 * deepest);
}

// Overlap beyond the input's, at frames the capture has its own: character B moved 8 cm towards A
// in a short problem's start; the capsule term leaves less of it than a solve without capsules.
TEST(Capsules, OverlapBeyondTheInputsIsPenalised) {
  const SceneInput s = fatScene();
  const Preprocessed pre = preprocess(s, true);
  Settings st;
  st.scale = {1.0, 1.0};
  const Targets tg = makeTargets(s, pre, st);
  std::vector<ProblemNode> nodes = {{20, false}, {21, true}, {22, true}, {23, true}, {24, false}};
  std::vector<double> source = s.positions;
  for (int f = 21; f <= 23; f++)
    for (int v = 17; v < 34; v++) source[(size_t(f) * s.vertices + v) * 3 + 2] -= 0.08;
  // summed depth below the input's own distance, over the pairs closer than r1 + r2 in the input
  auto beyondInput = [&](const ProblemState& ps) {
    double sum = 0;
    for (int t = 1; t <= 3; t++)
      for (auto [i, j] : pre.capsulePairs) {
        const Bone &P = s.bones[i], &Q = s.bones[j];
        auto ref = [&](int v) { return Eigen::Vector3d(ps.reference(ps.frameOf(t), v)); };
        auto cur = [&](int v) { return Eigen::Vector3d(ps.pos(t, v)); };
        const double dref = closestSegmentPoints(ref(P.a), ref(P.b), ref(Q.a), ref(Q.b)).distance;
        if (dref >= P.radius + Q.radius) continue;
        sum += std::max(0.0, dref - closestSegmentPoints(cur(P.a), cur(P.b), cur(Q.a), cur(Q.b)).distance);
      }
    return sum;
  };
  double depth[2];
  for (int collisions : {0, 1}) {
    st.collisions = collisions;
    SpacetimeProblem p({&s, &pre, &st, &tg, nullptr}, nodes, source.data());
    const std::vector<IterationStats> stats = p.solve(5, 0, nullptr);
    if (collisions) EXPECT_GT(stats[1].activeCollisions, 0);
    depth[collisions] = beyondInput(p.state());
  }
  EXPECT_GT(depth[0], 0.05) << "without capsules the shift is not all undone";
  EXPECT_LT(depth[1], 0.5 * depth[0]);
}

// Lv0 chunks whose keyframes stay above the bar iterate on up to lv0Max, lowering the objective
// (on this fixture not the bone error, which the other terms pull against; on the tight embrace
// of bench:paper --tight it falls, 0.87 -> 0.61 %); with no bar they stop at lv0.
TEST(Polish, Lv0AboveTheBarIteratesOn) {
  Retargeter r(fixture::twoCharacterScene(90));
  Settings st = mrScaled(0);
  st.lv0Iterations = 10;
  st.lv0MaxIterations = 20;
  st.boneWeightAboveBar = 1;  // the same objective throughout (the staged weights: the next test)
  const RetargetResult longer = r.run(st);
  st.boneErrorBar = 0;
  const RetargetResult plain = r.run(st);
  ASSERT_EQ(plain.lv0Stats.size(), 10u);
  ASSERT_GT(plain.lv0Stats.back().boneErrorPct, 100 * 0.002 * 0.3) << "the case must be above the bar";
  EXPECT_GT(longer.lv0Stats.size(), 10u);
  EXPECT_LE(longer.lv0Stats.size(), 20u);
  ASSERT_GE(plain.lv0Stats.back().energy, 0);
  EXPECT_LT(longer.lv0Stats.back().energy, plain.lv0Stats.back().energy);
}

// With boneWeightAboveBar the chunk runs on in stages of a heavier bone weight (the penalty
// method's continuation) and its windows take the last one: the bone error of the whole result
// falls below what the same iterations of the settings' objective leave, and is below what the
// plain solve leaves. A case below the bar after lv0 iterations is solved exactly as without it.
TEST(Polish, Lv0AboveTheBarRunsOnWithHeavierBones) {
  Retargeter r(fixture::twoCharacterScene(90));
  Settings st = mrScaled(0);
  st.lv0Iterations = 10;
  st.lv0MaxIterations = 20;
  st.boneWeightAboveBar = 2;
  const RetargetResult staged = r.run(st);
  st.boneWeightAboveBar = 1;
  const RetargetResult same = r.run(st);
  st.boneErrorBar = 0;
  const RetargetResult plain = r.run(st);
  const Targets tg = makeTargets(r.scene(), r.preprocessed(), st);
  auto whole = [&](const RetargetResult& x) { return boneErrorPctOf(r.scene(), tg, x.positions.data(), 0, 89); };
  EXPECT_GT(staged.lv0Stats.size(), 10u);
  EXPECT_LE(staged.lv0Stats.size(), 20u);
  EXPECT_LT(whole(staged), 0.9 * whole(same));
  EXPECT_LT(whole(staged), 0.9 * whole(plain));

  st.boneErrorBar = 1;  // a bar of 30 %: every chunk is below it
  const RetargetResult belowOne = r.run(st);
  st.boneWeightAboveBar = 2;
  const RetargetResult belowTwo = r.run(st);
  EXPECT_EQ(belowTwo.lv0Stats.size(), 10u);
  EXPECT_EQ(belowOne.positions, belowTwo.positions);
}

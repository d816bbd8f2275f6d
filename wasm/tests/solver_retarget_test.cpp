// Tests of the whole method on a procedural scene: SP and MR reach the scaled bone lengths,
// planted feet stay exactly fixed, Lv1 leaves keyframes untouched, cancellation stops within
// one iteration, and results do not depend on the thread count.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <atomic>

#include "solver/metrics.h"
#include "solver/retarget.h"
#include "solver_fixture.h"

using namespace duet;

namespace {
Settings scaled(Method m, double a = 1.1, double b = 0.9) {
  Settings st;
  st.method = m;
  st.scale = {a, b};
  return st;
}
}  // namespace

TEST(Retarget, BoneErrorFallsWithIterationsAndEndsSmall) {
  Retargeter r(fixture::twoCharacterScene());
  for (Method m : {Method::SP, Method::MR}) {
    Settings st = scaled(m);
    st.spIterations = 20;
    st.lv0Iterations = 20;
    st.anderson = 0;      // plain local-global: each step lowers the error (acceleration trades that for speed)
    st.boneErrorBar = 0;  // exactly lv0 iterations of one objective (the bar's stages: solver_polish_test.cpp)
    const RetargetResult res = r.run(st);
    const auto& stats = m == Method::SP ? res.spStats : res.lv0Stats;
    ASSERT_EQ(int(stats.size()), 20);
    // after the morph (first half), each iteration gets closer to the target lengths
    for (size_t i = 11; i < stats.size(); i++) EXPECT_LE(stats[i].boneErrorPct, stats[i - 1].boneErrorPct + 1e-9) << i;
    EXPECT_LT(stats.back().boneErrorPct, stats[9].boneErrorPct);
    const Targets tg = makeTargets(r.scene(), r.preprocessed(), st);
    const Metrics mm = measure(r.scene(), r.preprocessed(), tg, res.positions.data());
    const Metrics naive = measure(r.scene(), r.preprocessed(), tg, tg.naive.data());
    // the fixture's bones stretch a little in the reference itself (naive: mean lengths)
    EXPECT_LT(naive.boneErrorPct, 0.5);
    EXPECT_LT(mm.boneErrorPct, 5.0) << (m == Method::SP ? "SP" : "MR");
    EXPECT_LT(mm.boneErrorPct, stats[4].boneErrorPct) << "iterations after the morph reduce the error";
    EXPECT_LT(mm.contactErrorMm, naive.contactErrorMm)
        << "contacts are kept better than by scaling each character alone";
  }
}

TEST(Retarget, PlantedFeetAreExactlyFixed) {
  Retargeter r(fixture::twoCharacterScene());
  const RetargetResult res = r.run(scaled(Method::MR, 1.2, 0.8));
  const Targets tg = makeTargets(r.scene(), r.preprocessed(), scaled(Method::MR, 1.2, 0.8));
  int planted = 0;
  const int V = r.scene().vertices;
  for (int f = 0; f < r.scene().frames; f++) {
    for (int v = 0; v < V; v++) {
      if (!tg.planted[size_t(f) * V + v]) continue;
      planted++;
      for (int c = 0; c < 3; c++)
        EXPECT_EQ(res.positions[(size_t(f) * V + v) * 3 + c], tg.plantTarget[(size_t(f) * V + v) * 3 + c]);
    }
  }
  EXPECT_GT(planted, r.scene().frames * 4);  // the fixture's feet never move
  EXPECT_LT(measure(r.scene(), r.preprocessed(), tg, res.positions.data()).footSlideMaxMm, 1e-9);
}

TEST(Retarget, Lv1LeavesKeyframesUntouched) {
  Retargeter r(fixture::twoCharacterScene());
  Settings st = scaled(Method::MR);
  st.lv1Iterations = 0;
  const RetargetResult lv0 = r.run(st);
  st.lv1Iterations = 5;
  const RetargetResult full = r.run(st);
  ASSERT_EQ(lv0.keyframes, full.keyframes);
  ASSERT_GE(full.windows.size(), 3u);
  const size_t fs = size_t(r.scene().vertices) * 3;
  for (int k : full.keyframes)
    for (size_t q = 0; q < fs; q++) EXPECT_EQ(full.positions[k * fs + q], lv0.positions[k * fs + q]);
  // ... and does change the in-between frames
  double moved = 0;
  for (size_t q = 0; q < full.positions.size(); q++)
    moved = std::max(moved, std::abs(full.positions[q] - full.preview[q]));
  EXPECT_GT(moved, 1e-4);
}

TEST(Retarget, SameResultWithOneOrTwoThreads) {
  Retargeter r(fixture::twoCharacterScene(90));
  Settings st = scaled(Method::MR);
  st.threads = 1;
  const RetargetResult one = r.run(st);
  st.threads = 2;
  const RetargetResult two = r.run(st);
  ASSERT_EQ(one.positions.size(), two.positions.size());
  for (size_t q = 0; q < one.positions.size(); q++) ASSERT_EQ(one.positions[q], two.positions[q]);
}

TEST(Retarget, CancellationStopsWithinOneIteration) {
  Retargeter r(fixture::twoCharacterScene());
  Settings st = scaled(Method::SP);
  st.spIterations = 30;
  std::atomic<int> asked{0};
  const RetargetResult res = r.run(st, nullptr, [&]() { return ++asked > 3; });
  EXPECT_TRUE(res.cancelled);
  EXPECT_EQ(res.spStats.size(), 3u);
}

TEST(Retarget, WindowsArePlayedFromThePlayhead) {
  const std::vector<std::pair<int, int>> w = {{0, 5}, {5, 10}, {10, 15}, {15, 20}};
  EXPECT_EQ(windowOrder(w, 0), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(windowOrder(w, 11), (std::vector<int>{2, 3, 0, 1}));
  EXPECT_EQ(windowOrder(w, 15), (std::vector<int>{3, 0, 1, 2}));
}

// Gauss-Newton and local-global minimise the same objective: Gauss-Newton goes down it in fewer
// (dearer) iterations than plain local-global, its backtracking never lets the objective grow, and 40 of its
// iterations end lower than 200 local-global ones.
TEST(GaussNewton, ConvergesInFewerIterations) {
  Retargeter r(fixture::twoCharacterScene());
  auto run = [&](Solver solver, int iterations) {
    Settings st = scaled(Method::SP, 1.2, 0.8);
    st.solver = solver;
    st.anderson = 0;  // against plain local-global
    st.spIterations = iterations;
    st.traceEnergy = true;
    st.collisions = false;  // capsule terms come and go with the active set; the objective leaves them out
    return r.run(st).spStats;
  };
  const auto gn = run(Solver::GaussNewton, 40), lg = run(Solver::LocalGlobal, 12),
             lgLong = run(Solver::LocalGlobal, 200);
  ASSERT_EQ(gn.size(), 40u);
  for (size_t i = 2; i < gn.size(); i++)
    EXPECT_LE(gn[i].energy, gn[i - 1].energy * (1 + 1e-4))
        << i;  // the rotation fit (tr(R^T A)) is not the objective: tiny rises
  EXPECT_LT(gn[2].boneErrorPct, lg[2].boneErrorPct);
  EXPECT_LT(gn[11].energy, lg.back().energy);
  EXPECT_LT(gn.back().energy, lgLong.back().energy);
}

TEST(GaussNewton, RefusesAProblemTooLargeForItsMemoryBound) {
#ifdef __EMSCRIPTEN__
  const int frames = 1500;
#else
  const int frames = 9000;  // the native bound is 2 GiB
#endif
  Retargeter r(fixture::twoCharacterScene(frames));
  Settings st = scaled(Method::SP);
  st.solver = Solver::GaussNewton;
  st.spIterations = 1;
  try {
    r.run(st);
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Gauss-Newton on " + std::to_string(frames) + " frames needs"),
              std::string::npos)
        << e.what();
  }
}

// Anderson acceleration of the local-global iterations: at equal iterations a lower objective
// and bone error than plain local-global; its safeguard keeps the objective from growing.
TEST(LocalGlobal, AndersonAccelerationLowersTheObjectiveAtEqualIterations) {
  Retargeter r(fixture::twoCharacterScene());
  auto run = [&](int history) {
    Settings st = scaled(Method::SP, 1.2, 0.8);
    st.anderson = history;
    st.spIterations = 15;
    st.traceEnergy = true;
    st.collisions = false;
    return r.run(st).spStats;
  };
  const auto plain = run(0), aa = run(5);
  ASSERT_EQ(aa.size(), 15u);
  EXPECT_LT(aa.back().energy, 0.95 * plain.back().energy);
  EXPECT_LT(aa.back().boneErrorPct, plain.back().boneErrorPct);
  for (size_t i = 2; i < aa.size(); i++) EXPECT_LE(aa[i].energy, aa[i - 1].energy * (1 + 1e-3)) << i;
}

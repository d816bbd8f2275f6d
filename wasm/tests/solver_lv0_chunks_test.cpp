// Tests of Lv0 in chunks (solver/lv0_chunks.h, solver/multiresolution.h): the plan covers every
// keyframe once, a short take is one problem, and a chunked solve does not depend on the thread
// count or the playhead, stays close to the one-problem Lv0 and can be cancelled.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "solver/lv0_chunks.h"
#include "solver/retarget.h"
#include "solver_fixture.h"

using namespace duet;

namespace {
Settings chunked() {
  Settings st;
  st.method = Method::MR;
  st.scale = {1.1, 0.9};
  st.lv0Chunk = 8;
  st.lv0Overlap = 3;
  return st;
}
}  // namespace

TEST(Lv0Chunks, OwnEveryKeyOnceWithClampedOverlap) {
  const auto one = lv0Chunks(20, 8, 6);  // 20 <= 8 + 2 * 6: one problem
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].first, 0);
  EXPECT_EQ(one[0].last, 19);
  const auto c = lv0Chunks(100, 16, 4);
  ASSERT_EQ(c.size(), 7u);
  int next = 0;
  for (const Lv0Chunk& ch : c) {
    EXPECT_EQ(ch.ownFirst, next);
    EXPECT_EQ(ch.first, std::max(0, ch.ownFirst - 4));
    EXPECT_EQ(ch.last, std::min(99, ch.ownLast + 4));
    EXPECT_LE(ch.ownLast - ch.ownFirst + 1, 16);
    next = ch.ownLast + 1;
  }
  EXPECT_EQ(next, 100);
}

TEST(Lv0Chunks, SameResultWhateverTheThreadsAndThePlayhead) {
  Retargeter r(fixture::twoCharacterScene(300));
  Settings st = chunked();
  st.threads = 1;
  const RetargetResult a = r.run(st);
  EXPECT_GT(a.lv0Chunks, 2);
  st.threads = 2;
  st.playhead = 200;
  const RetargetResult b = r.run(st);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (size_t q = 0; q < a.positions.size(); q++) ASSERT_EQ(a.positions[q], b.positions[q]);
  // Lv1 keeps the keyframes of the chunked Lv0 preview
  const size_t n = size_t(r.scene().vertices) * 3;
  for (int k : a.keyframes)
    for (size_t q = 0; q < n; q++) ASSERT_EQ(a.positions[k * n + q], a.preview[k * n + q]);
}

TEST(Lv0Chunks, CloseToOneProblem) {
  Retargeter r(fixture::twoCharacterScene(300));
  Settings st = chunked();
  st.threads = 2;
  // the same iterations in every chunk and the whole (above the bone error bar, each chunk, and
  // the whole, would iterate on until its own keyframes are below it)
  st.boneErrorBar = 0;
  const RetargetResult parts = r.run(st);
  st.lv0Chunk = 100000;
  const RetargetResult whole = r.run(st);
  EXPECT_EQ(whole.lv0Chunks, 1);
  double worst = 0;
  for (size_t q = 0; q < whole.positions.size(); q++)
    worst = std::max(worst, std::abs(parts.positions[q] - whole.positions[q]));
  EXPECT_LT(worst, 0.005) << "metres";
  EXPECT_GT(worst, 0.0);  // the chunks are real: not one problem under another name
}

TEST(Lv0Chunks, CancellationStopsEveryTask) {
  Retargeter r(fixture::twoCharacterScene(300));
  Settings st = chunked();
  st.threads = 2;
  std::atomic<int> asked{0};
  const RetargetResult res = r.run(st, nullptr, [&]() { return ++asked > 25; });
  EXPECT_TRUE(res.cancelled);
}

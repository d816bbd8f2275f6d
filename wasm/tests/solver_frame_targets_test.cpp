// Tests of the per-frame targets made on demand (solver/frame_targets.h): made for frame ranges
// in any order, in pieces, they are makeTargets' over the whole take, bit for bit (the plant
// groups across block borders, approaches next to them, a planted vertex in no foot's group).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "solver/frame_targets.h"
#include "solver/preprocess.h"
#include "solver_fixture.h"

using namespace duet;
using duet::fixture::twoCharacterScene;

namespace {

void expectSame(const Targets& a, const Targets& b) {
  ASSERT_EQ(a.naive.size(), b.naive.size());
  for (size_t i = 0; i < a.naive.size(); i++) ASSERT_EQ(a.naive[i], b.naive[i]) << "naive " << i;
  EXPECT_EQ(a.planted, b.planted);
  for (size_t i = 0; i < a.plantTarget.size(); i++) ASSERT_EQ(a.plantTarget[i], b.plantTarget[i]) << "plant " << i;
  ASSERT_EQ(a.approach.size(), b.approach.size());
  for (size_t f = 0; f < a.approach.size(); f++) {
    ASSERT_EQ(a.approach[f].size(), b.approach[f].size()) << "frame " << f;
    for (size_t k = 0; k < a.approach[f].size(); k++) {
      EXPECT_EQ(a.approach[f][k].vertex, b.approach[f][k].vertex);
      EXPECT_EQ(a.approach[f][k].weight, b.approach[f][k].weight);
      for (int c = 0; c < 3; c++) EXPECT_EQ(a.approach[f][k].target[c], b.approach[f][k].target[c]);
    }
  }
}

}  // namespace

TEST(FrameTargets, PiecesInAnyOrderAreTheWholeTakes) {
  const SceneInput s = twoCharacterScene(200);
  Preprocessed pre = preprocess(s, true);
  const int ankle = s.characters[0].feet[0].ankle, toe = s.characters[0].feet[0].toe;
  for (auto& p : pre.plants) p.clear();
  // groups that cross the 64-frame blocks, touch, overlap, and a vertex planted in no foot's group
  pre.plants[ankle] = {{5, 20}, {21, 40}, {60, 70}, {120, 130}};
  pre.plants[toe] = {{10, 66}, {127, 129}, {150, 199}};
  pre.plants[3] = {{100, 110}};
  for (bool clean : {false, true}) {
    Settings st;
    st.scale = {1.1, 0.9};
    st.cleanFootSkate = clean;
    const Targets whole = makeTargets(s, pre, st);
    Targets pieces = boneTargets(s, pre, st);
    FrameTargets frames(s, pre, st, pieces);
    for (auto [a, b] : std::vector<std::pair<int, int>>{{130, 140}, {0, 5}, {62, 66}, {199, 199}, {64, 64}, {0, 199}})
      frames.ensure(a, b);
    expectSame(whole, pieces);
    size_t approaches = 0;
    for (const auto& a : whole.approach) approaches += a.size();
    EXPECT_GT(approaches, 20u) << "the case has approaches to compare";
  }
}

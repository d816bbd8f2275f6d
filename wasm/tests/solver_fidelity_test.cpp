// Fidelity (issue #13): every scale 1 returns the input, plants follow the scaled input foot (or
// hold still when cleanFootSkate asks), a foot that slides in the input is not planted, and the
// fidelity measures say what they should on motions whose answer is known.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>

#include "api/solver_codec.h"
#include "solver/fidelity.h"
#include "solver/foot_plants.h"
#include "solver/retarget.h"
#include "solver_fixture.h"

using namespace duet;

namespace {

constexpr int kLeftAnkle = 12, kLeftToe = 15;  // character 0 (solver_fixture.h)

// The fixture with character 0's left foot drifting along x at `speed` m/s over the whole clip
// (on the floor, at its usual height): a foot that slides.
SceneInput slidingFoot(double speed, int frames = 60) {
  SceneInput s = fixture::twoCharacterScene(frames);
  for (int f = 0; f < s.frames; f++)
    for (int v : {kLeftAnkle, kLeftToe}) s.positions[(size_t(f) * s.vertices + v) * 3] += speed * f / s.fps;
  return s;
}

// Rigid bodies (every bone keeps its length, as in a BVH): the fixture's first frame, character 0
// gliding along x at `speed` m/s (its feet with it), character 1 swinging its left forearm
// about the elbow.
SceneInput rigidScene(double speed, int frames = 60) {
  SceneInput s = fixture::twoCharacterScene(frames);
  const int V = s.vertices, P = V / 2;
  for (int f = 0; f < s.frames; f++) {
    double* p = &s.positions[size_t(f) * V * 3];
    std::copy_n(s.positions.begin(), V * 3, p);
    for (int v = 0; v < P; v++) p[3 * v] += speed * f / s.fps;
    const double a = 0.4 * std::sin(3.0 * f / s.fps);
    const int e = 3 * (P + 6), h = 3 * (P + 7);
    const double dy = p[h + 1] - p[e + 1], dz = p[h + 2] - p[e + 2];
    p[h + 1] = p[e + 1] + std::cos(a) * dy - std::sin(a) * dz;
    p[h + 2] = p[e + 2] + std::sin(a) * dy + std::cos(a) * dz;
  }
  return s;
}

// The fixture with quick detail: the hands and the head top tremble at 6 Hz, 2 cm.
SceneInput detailedScene(int frames) {
  SceneInput s = fixture::twoCharacterScene(frames);
  for (int f = 0; f < s.frames; f++)
    for (int v : {4, 7, 10, 21, 24, 27})
      s.positions[(size_t(f) * s.vertices + v) * 3 + 1] += 0.02 * std::sin(2 * M_PI * 6.0 * f / s.fps);
  return s;
}

double maxDeviation(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0;
  for (size_t i = 0; i + 2 < a.size(); i += 3)
    worst = std::max(worst, std::hypot(a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]));
  return worst;
}

}  // namespace

TEST(Fidelity, EveryScaleOneReturnsTheInput) {
  // a slow drift below the plant speed limit: the feet are planted and their reference moves
  Retargeter r(rigidScene(0.05));
  ASSERT_FALSE(r.preprocessed().plants[kLeftAnkle].empty()) << "the drifting foot is still planted (below the limit)";
  for (Method m : {Method::MR, Method::SP}) {
    Settings st;
    st.method = m;
    st.scale = {1.0, 1.0};
    const RetargetResult res = r.run(st);
    EXPECT_LT(maxDeviation(res.positions, r.scene().positions), 1e-6) << (m == Method::MR ? "MR" : "SP");
    const Targets tg = makeTargets(r.scene(), r.preprocessed(), st);
    const Fidelity fid = measureFidelity(r.scene(), r.preprocessed(), tg, st, res);
    EXPECT_TRUE(fid.identity);
    EXPECT_LT(fid.identityMaxMm, 1e-3);
    EXPECT_GT(fid.inputFootSlideMaxMm, 10.0) << "the input's own drift is reported";
  }
}

TEST(Fidelity, PlantsFollowTheScaledInputUnlessCleanFootSkate) {
  const SceneInput s = slidingFoot(0.05);
  const Preprocessed pre = preprocess(s, true);
  const auto& phases = pre.plants[kLeftToe];
  ASSERT_FALSE(phases.empty());
  const auto [a, b] = phases.front();
  ASSERT_GT(b - a, 5);
  const int V = s.vertices;
  for (bool clean : {false, true}) {
    Settings st = parseSettings(std::string("scale=1.2,0.8\n") + (clean ? "cleanFootSkate=1\n" : ""), 2);
    EXPECT_EQ(st.cleanFootSkate, clean);
    const Targets tg = makeTargets(s, pre, st);
    for (int f = a + 1; f <= b; f++) {
      for (int c = 0; c < 3; c++) {
        const size_t i = (size_t(f) * V + kLeftToe) * 3 + c, h = (size_t(f - 1) * V + kLeftToe) * 3 + c;
        const double step = tg.plantTarget[i] - tg.plantTarget[h], refStep = s.positions[i] - s.positions[h];
        EXPECT_NEAR(step, clean ? 0.0 : 1.2 * refStep, 1e-12) << "frame " << f << " axis " << c;
      }
    }
  }
  EXPECT_THROW(parseSettings("cleanFootSkate=2\n", 2), std::invalid_argument);
}

TEST(Fidelity, AFootThatSlidesInTheInputIsNotPlanted) {
  // 0.3 m/s: under the old speed limit (0.35 m/s), which planted it and pinned a sliding foot
  const auto plants = detectPlants(slidingFoot(0.3));
  EXPECT_TRUE(plants[kLeftAnkle].empty());
  EXPECT_TRUE(plants[kLeftToe].empty());
  EXPECT_FALSE(plants[14].empty()) << "the still right foot is planted";
  EXPECT_FALSE(plants[16].empty());
  // whatever is planted is really still: the reference speed inside phases stays under the limit
  const SceneInput s = slidingFoot(0.1);
  Retargeter r(s);
  Settings st;
  st.scale = {1.0, 1.0};
  const RetargetResult res = r.run(st);
  const Targets tg = makeTargets(r.scene(), r.preprocessed(), st);
  const Fidelity fid = measureFidelity(r.scene(), r.preprocessed(), tg, st, res);
  EXPECT_LE(fid.plantSpeedMax, PlantDetection{}.speedLimit + 1e-12);
}

TEST(Fidelity, DetailMeasureSeesLostDetailAndBordersSeeSeams) {
  Retargeter r(detailedScene(90));
  Settings st;
  st.scale = {1.1, 0.9};
  RetargetResult res = r.run(st);
  const Targets tg = makeTargets(r.scene(), r.preprocessed(), st);
  const Fidelity fid = measureFidelity(r.scene(), r.preprocessed(), tg, st, res);
  EXPECT_DOUBLE_EQ(fid.detailKeptNaive, 1.0);
  EXPECT_GT(fid.detailKept, fid.detailKeptInterpolation) << "Lv1 keeps more detail than interpolating keyframes";
  ASSERT_GT(fid.borders, 0);
  EXPECT_GT(fid.borderRatio, 0);
  // the naive retarget itself as a "result": all its detail, and a seam put into it at one border
  RetargetResult naive = res;
  naive.positions.assign(tg.naive.begin(), tg.naive.end());
  const Fidelity smooth = measureFidelity(r.scene(), r.preprocessed(), tg, st, naive);
  EXPECT_NEAR(smooth.detailKept, 1.0, 1e-12);
  // seams: a displacement of +-1 cm alternating at the keyframes, linear in between (a velocity
  // kink at every border, what independent windows without context would make)
  const int V = r.scene().vertices;
  for (size_t i = 0; i + 1 < res.keyframes.size(); i++) {
    const int k0 = res.keyframes[i], k1 = res.keyframes[i + 1];
    const double d0 = i % 2 ? 0.01 : -0.01;
    for (int f = k0; f < k1; f++)
      for (int v = 0; v < V; v++) naive.positions[(size_t(f) * V + v) * 3] += d0 * (1 - 2.0 * (f - k0) / (k1 - k0));
  }
  const Fidelity seam = measureFidelity(r.scene(), r.preprocessed(), tg, st, naive);
  EXPECT_GT(seam.borderRatio, 1.5 * smooth.borderRatio) << "smooth " << smooth.borderRatio;
}

TEST(Fidelity, HeelAndBallTargetsKeepTheFootAndDoNotJumpBetweenPieces) {
  // 0.1 m/s: the drift limit cuts the plants into pieces that touch
  const SceneInput s = slidingFoot(0.1, 90);
  const Preprocessed pre = preprocess(s, true);
  ASSERT_GE(pre.plants[kLeftToe].size(), 2u);
  Settings st;
  st.scale = {1.2, 0.8};
  const Targets tg = makeTargets(s, pre, st);
  const int V = s.vertices;
  auto at = [&](const auto& p, int f, int v, int c) { return p[(size_t(f) * V + v) * 3 + c]; };
  int both = 0, steps = 0;
  for (int f = 1; f < s.frames; f++) {
    for (int v : {kLeftAnkle, kLeftToe}) {
      if (!tg.planted[size_t(f) * V + v] || !tg.planted[size_t(f - 1) * V + v]) continue;
      steps++;
      for (int c = 0; c < 3; c++)
        EXPECT_NEAR(at(tg.plantTarget, f, v, c) - at(tg.plantTarget, f - 1, v, c),
                    1.2 * (at(s.positions, f, v, c) - at(s.positions, f - 1, v, c)), 1e-12)
            << "vertex " << v << " frame " << f;
    }
    if (!tg.planted[size_t(f) * V + kLeftAnkle] || !tg.planted[size_t(f) * V + kLeftToe]) continue;
    both++;
    double target = 0, reference = 0;
    for (int c = 0; c < 3; c++) {
      target += std::pow(at(tg.plantTarget, f, kLeftAnkle, c) - at(tg.plantTarget, f, kLeftToe, c), 2);
      reference += std::pow(at(s.positions, f, kLeftAnkle, c) - at(s.positions, f, kLeftToe, c), 2);
    }
    EXPECT_NEAR(std::sqrt(target), 1.2 * std::sqrt(reference), 1e-12) << "frame " << f;
  }
  EXPECT_GT(both, 10);
  EXPECT_GT(steps, 20);
}

// Props (issue 18) in the solver: the scene codec carries them, the settings give each its
// scale, a fixed prop never moves, a moving prop stays rigid and is pushed out of the bodies'
// capsules, the box geometry's signed distance.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include "api/solver_codec.h"
#include "geometry/prop_box.h"
#include "geometry/prop_shape.h"
#include "solver/prop_metrics.h"
#include "solver/retarget.h"
#include "solver/targets.h"
#include "solver_fixture.h"

using namespace duet;

namespace {
// a box under character 0's hanging right hand, which rests on it (1 cm into it, the capsules' skin)
SceneInput carryScene(bool fixed) {
  SceneInput s = fixture::twoCharacterScene(40);
  fixture::addBoxProp(
      s,
      [](int f) {
        return std::array<double, 3>{-0.24 + 0.01 * std::sin(2.0 * f / 30.0), 0.79, -0.22};
      },
      {0.08, 0.08, 0.08}, fixed, fixed ? 0.0 : 0.01);
  return s;
}
}  // namespace

TEST(Props, TheCodecCarriesThePropsSection) {
  SceneInput s = carryScene(false);
  s.props[0].scaleWith = 1;
  const std::vector<uint8_t> bytes = encodeScene(s);
  const SceneInput back = decodeScene(bytes.data(), bytes.size());
  ASSERT_EQ(back.props.size(), 1u);
  EXPECT_EQ(back.props[0].character, 2);
  EXPECT_FALSE(back.props[0].fixed);
  EXPECT_EQ(back.props[0].scaleWith, 1);
  EXPECT_EQ(back.props[0].points, s.props[0].points);
  std::vector<uint8_t> cut(bytes.begin(), bytes.end() - 4);
  EXPECT_THROW(decodeScene(cut.data(), cut.size()), std::invalid_argument);
}

TEST(Props, SettingsNameTheBodiesAndThePropTakesItsCharactersScale) {
  SceneInput s = carryScene(false);
  s.props[0].scaleWith = 0;
  const Settings st = parseSettings("scale=1.2,0.8\n", s);
  ASSERT_EQ(st.scale.size(), 3u);
  EXPECT_DOUBLE_EQ(st.scale[2], 1.2);
  s.props[0].fixed = true;
  EXPECT_DOUBLE_EQ(parseSettings("scale=1.2,0.8\n", s).scale[2], 1.0);
  EXPECT_THROW(parseSettings("scale=1.2,0.8,1\n", s), std::invalid_argument);
}

TEST(Props, APropWithBonesOrForeignPointsIsRefused) {
  SceneInput s = carryScene(false);
  s.props[0].points[3] = 0;  // a body's vertex
  EXPECT_THROW(validateScene(s), std::invalid_argument);
  s = carryScene(false);
  s.bones.push_back({s.props[0].points[0], s.props[0].points[1], 2, kSpine, 0.05, 0.0});
  EXPECT_THROW(validateScene(s), std::invalid_argument);
}

TEST(Props, AFixedPropStaysAndAMovingOneStaysRigidAndOutOfTheCapsules) {
  for (bool fixed : {true, false}) {
    Retargeter r(carryScene(fixed));
    const Settings st = parseSettings("scale=1.2,1.2\n", r.scene());
    const RetargetResult res = r.run(st);
    const Targets tg = makeTargets(r.scene(), r.preprocessed(), st);
    const PropMetrics m = measureProps(r.scene(), tg, res.positions.data());
    const PropMetrics naive = measureProps(r.scene(), tg, tg.naive.data());
    if (fixed)
      EXPECT_EQ(m.fixedDisplacementMaxMm, 0.0);
    else
      EXPECT_LT(m.rigidityMaxPct, 0.1);
    EXPECT_LE(m.penetrationMaxMm, m.referencePenetrationMaxMm + 1.0)
        << (fixed ? "fixed" : "moving") << ", naive " << naive.penetrationMaxMm;
    EXPECT_LT(m.contactChangeMm, naive.contactChangeMm) << (fixed ? "fixed" : "moving");
  }
}

TEST(Props, BoxSignedDistance) {
  std::array<Eigen::Vector3d, 8> c;
  for (int k = 0; k < 8; k++) c[k] = Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 2 : -2, k & 4 ? 3 : -3);
  const PropBox box = boxFromCorners(c);
  EXPECT_NEAR(nearestBoxPoint(box, {0, 0, 0}).distance, -1.0, 1e-12);
  EXPECT_NEAR(nearestBoxPoint(box, {2, 0, 0}).distance, 1.0, 1e-12);
  EXPECT_NEAR(nearestBoxPoint(box, {2, 3, 0}).distance, std::sqrt(2.0), 1e-12);
  const BoxPoint p = nearestBoxPoint(box, {0.5, 1.9, 0});
  EXPECT_EQ(p.face, 3);  // +y
  EXPECT_NEAR(p.distance, -0.1, 1e-12);
  const auto w = cornerWeights(p.fraction);
  Eigen::Vector3d q(0, 0, 0);
  for (int k = 0; k < 8; k++) q += w[k] * c[k];
  EXPECT_NEAR((q - Eigen::Vector3d(0.5, 2, 0)).norm(), 0.0, 1e-12);
  const SegmentBoxPoint sp = nearestSegmentShapePoint(shapeFromCorners(c, {}), {-3, 0, 0}, {3, 0, 0});
  EXPECT_NEAR(sp.box.distance, -1.0, 1e-9);
}

TEST(Props, HullSignedDistance) {
  // a 2 m cube cut by x + y <= 1 in box fractions: a wedge; the box's own 6 planes as well
  std::array<Eigen::Vector3d, 8> c;
  for (int k = 0; k < 8; k++) c[k] = Eigen::Vector3d(k & 1 ? 2 : 0, k & 2 ? 2 : 0, k & 4 ? 2 : 0);
  std::vector<std::array<double, 4>> hull = {{1, 1, 0, 1}};
  for (int k = 0; k < 3; k++) {
    std::array<double, 4> hi{0, 0, 0, 1}, lo{0, 0, 0, 0};
    hi[k] = 1;
    lo[k] = -1;
    hull.push_back(hi);
    hull.push_back(lo);
  }
  const PropShape shape = shapeFromCorners(c, hull);
  // inside the box, outside the wedge: the cut's plane is (x + y) / sqrt(2) <= sqrt(2)
  const BoxPoint out = nearestShapePoint(shape, {1.6, 1.6, 1});
  EXPECT_NEAR(out.distance, 3.2 / std::sqrt(2.0) - std::sqrt(2.0), 1e-12);
  EXPECT_EQ(out.face, 6);
  EXPECT_NEAR((shapeNormal(shape, out.face) - Eigen::Vector3d(1, 1, 0).normalized()).norm(), 0.0, 1e-12);
  for (double s : out.fraction) EXPECT_NEAR(s, 0.5, 1e-12);  // projected on the cut at (1, 1, 1)
  // inside the wedge: minus the distance to its nearest face (z = 0 here)
  const BoxPoint in = nearestShapePoint(shape, {0.5, 0.5, 0.2});
  EXPECT_NEAR(in.distance, -0.2, 1e-12);
  EXPECT_EQ(in.face, 6 + 6);  // the -z plane
  // the box alone says the same point is deep inside
  EXPECT_LT(nearestBoxPoint(shape.box, {1.6, 1.6, 1}).distance, -0.3);
  // a capsule's axis across the cut: deepest where the cut and the x = 0 and y = 0 faces are
  // equally near, x = y = (2 - 2x) / sqrt(2), x = 2 / (2 + sqrt(2))
  const SegmentBoxPoint sp = nearestSegmentShapePoint(shape, {0.2, 0.2, 1}, {1.8, 1.8, 1});
  EXPECT_NEAR(sp.box.distance, -2 / (2 + std::sqrt(2.0)), 1e-4);  // the search's step: 2.3 m / 16 / 2^12
  // outside near the wedge's corner edge (the cut, x = 2 and y = 0 meet at (2, 0)): the Euclidean distance to it,
  // not the farthest plane's
  const BoxPoint edge = nearestShapePoint(shape, {2.5, 0.1, 1});
  EXPECT_NEAR(edge.distance, std::hypot(0.5, 0.1), 1e-6);  // the farthest plane, x = 2, says 0.5
  const auto we = cornerWeights(edge.fraction);
  Eigen::Vector3d qe(0, 0, 0);
  for (int k = 0; k < 8; k++) qe += we[k] * c[k];
  EXPECT_NEAR((qe - Eigen::Vector3d(2, 0, 1)).norm(), 0.0, 1e-6);
}

TEST(Props, TheBalanceMeasureSeesABodyOffItsFeet) {
  Retargeter r(fixture::twoCharacterScene(30));
  const Settings st = parseSettings("scale=1,1\n", r.scene());
  const Targets tg = makeTargets(r.scene(), r.preprocessed(), st);
  const BalanceMetrics still = measureBalance(r.scene(), r.preprocessed(), tg, r.scene().positions.data());
  EXPECT_GT(still.frames, 0);
  EXPECT_EQ(still.supportedShare, 1.0);
  // character 0's body (not its feet) 25 cm to the side: its centre of gravity leaves the support
  std::vector<double> off = r.scene().positions;
  const int V = r.scene().vertices;
  for (int f = 0; f < r.scene().frames; f++)
    for (int v : {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 13}) off[(size_t(f) * V + v) * 3] += 0.25;
  const BalanceMetrics pushed = measureBalance(r.scene(), r.preprocessed(), tg, off.data());
  EXPECT_NEAR(pushed.supportedShare, 0.5, 1e-9);  // character 1 still stands
  EXPECT_GT(pushed.worstMm, 100.0);
}

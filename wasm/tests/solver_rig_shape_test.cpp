// The rig shape term on the solver's own path: a cluster whose rest shape differs from the
// reference's (a wider pelvis, a turned chest) is taken by the solve, and without the term it
// is not; the scene buffer carries the clusters as section RSHP and refuses damaged ones.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include <Eigen/Geometry>

#include "api/solver_codec.h"
#include "solver/retarget.h"
#include "solver/terms/rig_shape_term.h"
#include "solver_fixture.h"

using namespace duet;

namespace {
Eigen::Vector3d at(const std::vector<double>& p, int V, int f, int v) {
  return Eigen::Vector3d(&p[(size_t(f) * V + v) * 3]);
}

// character 0's pelvis (root 0; spine 1, hips 11 and 13) with the hips 30 % wider than captured
SceneInput widePelvis() {
  SceneInput s = fixture::twoCharacterScene(20);
  ShapeCluster c{0, 0, {}};
  for (int v : {1, 11, 13}) {
    Eigen::Vector3d o = at(s.positions, s.vertices, 0, v) - at(s.positions, s.vertices, 0, 0);
    if (v != 1) o.x() *= 1.3;
    c.points.push_back({v, v == 1 ? kSpine : kLegs, {o.x(), o.y(), o.z()}});
  }
  s.shapeClusters.push_back(c);
  return s;
}

// the largest |(x_i - x_r) - R o_i| over the frames, R the best rotation (metres)
double worstResidual(const SceneInput& s, const std::vector<double>& p) {
  double worst = 0;
  for (int f = 0; f < s.frames; f++)
    for (const ShapeCluster& c : s.shapeClusters) {
      const Eigen::Vector3d r = at(p, s.vertices, f, c.root);
      Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
      for (const ShapePoint& q : c.points)
        A += (at(p, s.vertices, f, q.vertex) - r) * Eigen::Vector3d(q.offset[0], q.offset[1], q.offset[2]).transpose();
      const Eigen::Matrix3d R = bestRotation(A);
      for (const ShapePoint& q : c.points)
        worst = std::max(
            worst,
            (at(p, s.vertices, f, q.vertex) - r - R * Eigen::Vector3d(q.offset[0], q.offset[1], q.offset[2])).norm());
    }
  return worst;
}
}  // namespace

TEST(RigShape, TheSolveTakesTheRigsShape) {
  const SceneInput s = widePelvis();
  Retargeter r(s);
  Settings st;
  st.method = Method::SP;
  st.spIterations = 30;
  const double with = worstResidual(s, r.run(st).positions);
  st.weights.rigShape = 0;
  const double without = worstResidual(s, r.run(st).positions);
  EXPECT_GT(without, 0.02) << "the reference does not have the wider pelvis";
  EXPECT_LT(with, 0.002) << "without the term " << without;
}

TEST(RigShape, TheSceneBufferCarriesTheClustersAndRefusesDamagedOnes) {
  const SceneInput s = widePelvis();
  std::vector<uint8_t> bytes = encodeScene(s);
  const SceneInput back = decodeScene(bytes.data(), bytes.size());
  ASSERT_EQ(back.shapeClusters.size(), 1u);
  ASSERT_EQ(back.shapeClusters[0].points.size(), 3u);
  for (size_t i = 0; i < 3; i++) {
    EXPECT_EQ(back.shapeClusters[0].points[i].vertex, s.shapeClusters[0].points[i].vertex);
    EXPECT_EQ(back.shapeClusters[0].points[i].segment, s.shapeClusters[0].points[i].segment);
    EXPECT_EQ(back.shapeClusters[0].points[i].offset, s.shapeClusters[0].points[i].offset);
  }
  // without clusters the buffer is the plain DUETSCN2 one
  SceneInput plain = s;
  plain.shapeClusters.clear();
  EXPECT_EQ(encodeScene(plain).size() + 8 + 4 + 12 + 3 * 32, bytes.size());
  const size_t section = encodeScene(plain).size();
  auto fails = [](std::vector<uint8_t> b, const char* what) {
    try {
      decodeScene(b.data(), b.size());
      ADD_FAILURE() << "accepted " << what;
    } catch (const std::invalid_argument&) {
    }
  };
  std::vector<uint8_t> unknown = bytes;
  unknown[section] = 'X';
  fails(unknown, "an unknown section");
  std::vector<uint8_t> cut(bytes.begin(), bytes.end() - 5);
  fails(cut, "a cut section");
  std::vector<uint8_t> badVertex = bytes;
  const int32_t v = 9999;  // the first point's vertex: tag, length, count, character, root, points
  std::memcpy(badVertex.data() + section + 8 + 4 + 12, &v, 4);
  fails(badVertex, "a vertex out of range");
}

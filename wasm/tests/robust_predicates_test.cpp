// The interaction mesh's exact predicates (mesh/robust_predicates.h: Shewchuk's, from the robust
// crate) against CGAL's Epick on the same points: the same sign, in general position and on the
// exact degeneracies the floor's grid makes (coplanar, cospherical and collinear points).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <random>
#include <vector>

#include "mesh/robust_predicates.h"

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using namespace duet;

namespace {

// general points, and points of a 3 x 3 x 3 lattice with a spacing of 0.1 m (many coplanar,
// collinear and cospherical quadruples), both with a few exact duplicates of the lattice's
std::vector<Point> samplePoints() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Point> pts;
  for (int i = 0; i < 12; i++) pts.emplace_back(u(rng), u(rng), u(rng));
  for (int x = 0; x < 3; x++)
    for (int y = 0; y < 3; y++)
      for (int z = 0; z < 3; z++) pts.emplace_back(0.1 * x, 0.1 * y, 0.1 * z);
  return pts;
}

}  // namespace

TEST(RobustPredicates, OrientationAsCgal) {
  const std::vector<Point> pts = samplePoints();
  std::mt19937 rng(11);
  std::uniform_int_distribution<size_t> pick(0, pts.size() - 1);
  int zeros = 0, signs[2] = {0, 0};
  for (int n = 0; n < 20000; n++) {
    const Point &p = pts[pick(rng)], &q = pts[pick(rng)], &r = pts[pick(rng)], &s = pts[pick(rng)];
    const CGAL::Orientation expected = K().orientation_3_object()(p, q, r, s);
    ASSERT_EQ(exactOrientation(p, q, r, s), expected) << p << " | " << q << " | " << r << " | " << s;
    if (expected == CGAL::ZERO)
      zeros++;
    else
      signs[expected == CGAL::POSITIVE]++;
  }
  // the draw covered both signs and the degenerate case
  EXPECT_GT(zeros, 100);
  EXPECT_GT(signs[0], 100);
  EXPECT_GT(signs[1], 100);
}

TEST(RobustPredicates, SideOfOrientedSphereAsCgal) {
  const std::vector<Point> pts = samplePoints();
  std::mt19937 rng(13);
  std::uniform_int_distribution<size_t> pick(0, pts.size() - 1);
  int on = 0, sides[2] = {0, 0};
  for (int n = 0; n < 20000; n++) {
    const Point &p = pts[pick(rng)], &q = pts[pick(rng)], &r = pts[pick(rng)], &s = pts[pick(rng)];
    const Point& t = pts[pick(rng)];
    if (K().orientation_3_object()(p, q, r, s) == CGAL::ZERO) continue;  // no sphere (CGAL's precondition)
    const CGAL::Oriented_side expected = K().side_of_oriented_sphere_3_object()(p, q, r, s, t);
    ASSERT_EQ(exactSideOfOrientedSphere(p, q, r, s, t), expected)
        << p << " | " << q << " | " << r << " | " << s << " | " << t;
    if (expected == CGAL::ON_ORIENTED_BOUNDARY)
      on++;
    else
      sides[expected == CGAL::ON_POSITIVE_SIDE]++;
  }
  EXPECT_GT(on, 100);
  EXPECT_GT(sides[0], 100);
  EXPECT_GT(sides[1], 100);
}

// the 2D ones on the lattice's points projected on a coordinate plane (collinear and cocircular
// quadruples), against CGAL's orientation and its coplanar in-circle test in the plane z = 0.1
TEST(RobustPredicates, PlaneTestsAsCgal) {
  std::vector<Point> pts;
  for (int x = 0; x < 4; x++)
    for (int y = 0; y < 4; y++) pts.emplace_back(0.1 * x + (x == 3 ? 0.013 : 0.0), 0.1 * y, 0.1);
  std::mt19937 rng(17);
  std::uniform_int_distribution<size_t> pick(0, pts.size() - 1);
  auto xy = [](const Point& p, double out[2]) { out[0] = p.x(), out[1] = p.y(); };
  int counts[3] = {0, 0, 0};
  for (int n = 0; n < 20000; n++) {
    const Point &p = pts[pick(rng)], &q = pts[pick(rng)], &r = pts[pick(rng)], &t = pts[pick(rng)];
    double a[2], b[2], c[2], d[2];
    xy(p, a), xy(q, b), xy(r, c), xy(t, d);
    using P2 = K::Point_2;
    const CGAL::Orientation o = K().orientation_2_object()(P2(a[0], a[1]), P2(b[0], b[1]), P2(c[0], c[1]));
    ASSERT_EQ(exactOrientation2(a, b, c), o);
    if (o == CGAL::COLLINEAR) continue;  // no circle (CGAL's precondition)
    const CGAL::Bounded_side expected = K().coplanar_side_of_bounded_circle_3_object()(p, q, r, t);
    ASSERT_EQ(exactSideOfBoundedCircle(a, b, c, d), expected) << p << " | " << q << " | " << r << " | " << t;
    counts[expected + 1]++;
  }
  EXPECT_GT(counts[0], 100);  // unbounded side
  EXPECT_GT(counts[1], 100);  // on the circle
  EXPECT_GT(counts[2], 100);  // bounded side
}

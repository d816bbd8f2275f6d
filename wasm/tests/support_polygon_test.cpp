// Tests of the support polygon (spade crate through its C ABI, wasm/src/geometry).
// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "geometry/support_polygon.h"

using duet::closestPointInPolygon;
using duet::convexHullIndices2d;
using duet::supportPolygon;
using V = Eigen::Vector2d;
using Poly = std::vector<V>;

namespace {
void expectNear(const V& a, const V& b, double tol = 1e-12) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
}
double signedArea(const Poly& p) {
  double a = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const V& u = p[i];
    const V& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - u.y() * v.x();
  }
  return a / 2;
}
}  // namespace

TEST(SupportPolygon, SquareWithDuplicatesAndCollinearPoints) {
  Poly pts = {{0, 0}, {2, 0},     {2, 2}, {0, 2},            // corners
              {1, 0}, {2, 1},     {1, 2}, {0, 1}, {0.5, 0},  // on the edges
              {1, 1}, {0.3, 1.7},                            // inside
              {2, 2}, {0, 0},     {1, 0}};                   // duplicates
  EXPECT_EQ(convexHullIndices2d(pts), (std::vector<int>{0, 1, 2, 3}));
  Poly poly = supportPolygon(pts);
  ASSERT_EQ(poly.size(), 4u);
  EXPECT_GT(signedArea(poly), 0);  // counter-clockwise
  EXPECT_DOUBLE_EQ(signedArea(poly), 4.0);
}

TEST(SupportPolygon, DegenerateInputs) {
  EXPECT_TRUE(supportPolygon({}).empty());
  Poly one = supportPolygon({{1.5, -2}});
  ASSERT_EQ(one.size(), 1u);
  expectNear(one[0], V(1.5, -2));
  EXPECT_EQ(convexHullIndices2d({{1, 1}, {1, 1}, {1, 1}}), (std::vector<int>{0}));
  Poly two = supportPolygon({{3, 1}, {1, 1}});
  ASSERT_EQ(two.size(), 2u);
  expectNear(two[0], V(1, 1));
  expectNear(two[1], V(3, 1));
  // collinear with duplicates: the two extreme points
  EXPECT_EQ(convexHullIndices2d({{1, 1}, {0, 0}, {3, 3}, {2, 2}, {0, 0}, {3, 3}}), (std::vector<int>{1, 2}));
  // non-finite points are ignored
  EXPECT_EQ(convexHullIndices2d({{NAN, 0}, {0, 0}, {1, 0}, {0, INFINITY}, {0, 1}}), (std::vector<int>{1, 2, 4}));
}

TEST(SupportPolygon, RandomPointsHullContainsAll) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0, 0.2);
  Poly pts;
  for (int i = 0; i < 300; ++i) pts.emplace_back(g(rng), g(rng));
  Poly poly = supportPolygon(pts);
  ASSERT_GE(poly.size(), 3u);
  for (size_t i = 0; i < poly.size(); ++i) {
    const V& a = poly[i];
    const V& b = poly[(i + 1) % poly.size()];
    const V& c = poly[(i + 2) % poly.size()];
    const V ab = b - a, bc = c - b;
    EXPECT_GT(ab.x() * bc.y() - ab.y() * bc.x(), 0) << "not strictly convex CCW at " << i;
    for (const V& q : pts) {
      const V aq = q - a;
      EXPECT_GE(ab.x() * aq.y() - ab.y() * aq.x(), -1e-12);
    }
  }
  // starts at the lexicographically smallest point
  for (const V& q : pts) EXPECT_TRUE(poly[0].x() < q.x() || (poly[0].x() == q.x() && poly[0].y() <= q.y()));
}

TEST(ClosestPointInPolygon, InsideOutsideAndVertexRegions) {
  Poly sq = supportPolygon({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  expectNear(closestPointInPolygon(sq, V(0.3, 0.6)), V(0.3, 0.6));  // inside: q itself
  expectNear(closestPointInPolygon(sq, V(1.0, 0.5)), V(1.0, 0.5));  // on the boundary
  expectNear(closestPointInPolygon(sq, V(0.4, -2)), V(0.4, 0));     // outside, edge region
  expectNear(closestPointInPolygon(sq, V(3, 0.25)), V(1, 0.25));
  expectNear(closestPointInPolygon(sq, V(2, 3)), V(1, 1));  // vertex region
  expectNear(closestPointInPolygon(sq, V(-1, -0.5)), V(0, 0));
  Poly tri = supportPolygon({{0, 0}, {4, 0}, {0, 3}});
  expectNear(closestPointInPolygon(tri, V(4, 3)), V(2.56, 1.08), 1e-12);
}

TEST(ClosestPointInPolygon, DegeneratePolygons) {
  expectNear(closestPointInPolygon({}, V(2, 3)), V(2, 3));
  expectNear(closestPointInPolygon({V(1, 1)}, V(2, 3)), V(1, 1));
  Poly seg = {V(0, 0), V(2, 0)};
  expectNear(closestPointInPolygon(seg, V(1, 5)), V(1, 0));
  expectNear(closestPointInPolygon(seg, V(-3, 1)), V(0, 0));
  expectNear(closestPointInPolygon(seg, V(9, -1)), V(2, 0));
}

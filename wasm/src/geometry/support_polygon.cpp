// Duet - support polygon. See support_polygon.h.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/support_polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace duet {

namespace {
// The sign of the orientation of (a, b, c), +1 when c lies left of a->b, or 0 when the double
// evaluation cannot be trusted: Shewchuk's orient2d filter with his error bound A (no underflow or
// overflow: the caller's coordinates are bounded away from both).
int certainOrientation(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  constexpr double eps = std::numeric_limits<double>::epsilon() / 2;
  constexpr double boundA = (3.0 + 16.0 * eps) * eps;
  const double left = (a.x() - c.x()) * (b.y() - c.y()), right = (a.y() - c.y()) * (b.x() - c.x());
  const double det = left - right, bound = boundA * (std::abs(left) + std::abs(right));
  return det > bound ? 1 : det < -bound ? -1 : 0;
}

// Coordinates spade takes as they are: finite, within its range, no -0 (spade's mitigate_underflow
// would move the tiny ones; a -0 and a 0 compare equal here and might not be merged there).
bool plainCoordinate(double x) {
  const double m = std::abs(x);
  return m <= 1e100 && (x == 0 ? !std::signbit(x) : m >= 1e-40);
}

// The hull by Andrew's monotone chain when every turn it takes is certain: then it is the exact
// hull spade computes (strict corners, CCW from the lexicographically smallest point, an exact
// duplicate reported by its first index). False when a turn is uncertain or the points are
// degenerate (fewer than 3 hull vertices, a coordinate spade would change): spade decides those.
// About 1/20 of spade's instructions for the 8-16 corners of a support polygon.
bool certainHull(const std::vector<Eigen::Vector2d>& pts, std::vector<int>& hull) {
  std::vector<int> order;
  order.reserve(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!plainCoordinate(pts[i].x()) || !plainCoordinate(pts[i].y())) return false;
    order.push_back(int(i));
  }
  auto less = [&](int i, int j) {
    return pts[i].x() < pts[j].x() || (pts[i].x() == pts[j].x() && pts[i].y() < pts[j].y());
  };
  std::stable_sort(order.begin(), order.end(), less);
  order.erase(std::unique(order.begin(), order.end(), [&](int i, int j) { return pts[i] == pts[j]; }), order.end());
  if (order.size() < 3) return false;
  hull.clear();
  auto chain = [&](auto first, auto last, size_t floor) {  // appends one half: lower, then upper
    for (auto it = first; it != last; ++it) {
      while (hull.size() >= floor + 2) {
        const int turn = certainOrientation(pts[hull[hull.size() - 2]], pts[hull.back()], pts[*it]);
        if (turn == 0) return false;
        if (turn > 0) break;
        hull.pop_back();
      }
      hull.push_back(*it);
    }
    hull.pop_back();  // the other half's first point
    return true;
  };
  if (!chain(order.begin(), order.end(), 0)) return false;
  if (!chain(order.rbegin(), order.rend(), hull.size())) return false;
  return hull.size() >= 3;
}
}  // namespace

std::vector<int> convexHullIndices2d(const std::vector<Eigen::Vector2d>& pts) {
  const size_t n = pts.size();
  if (n == 0) return {};
  std::vector<int> hull;
  if (certainHull(pts, hull)) return hull;
  std::vector<double> xy(2 * n);
  for (size_t i = 0; i < n; ++i) {
    xy[2 * i] = pts[i].x();
    xy[2 * i + 1] = pts[i].y();
  }
  std::vector<uint32_t> idx(n);
  size_t h = duet_convex_hull_2d(xy.data(), n, idx.data(), idx.size());
  h = std::min(h, n);
  return std::vector<int>(idx.begin(), idx.begin() + h);
}

std::vector<Eigen::Vector2d> supportPolygon(const std::vector<Eigen::Vector2d>& pts) {
  std::vector<Eigen::Vector2d> poly;
  for (int i : convexHullIndices2d(pts)) poly.push_back(pts[i]);
  return poly;
}

namespace {
Eigen::Vector2d closestOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& q) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  if (len2 <= 0.0) return a;
  const double t = std::clamp((q - a).dot(d) / len2, 0.0, 1.0);
  return a + t * d;
}
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
}  // namespace

Eigen::Vector2d closestPointInPolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q) {
  const size_t m = poly.size();
  if (m == 0) return q;
  if (m == 1) return poly[0];
  if (m == 2) return closestOnSegment(poly[0], poly[1], q);
  bool inside = true;
  for (size_t i = 0; i < m && inside; ++i) {
    const Eigen::Vector2d& a = poly[i];
    const Eigen::Vector2d& b = poly[(i + 1) % m];
    if (cross(b - a, q - a) < 0.0) inside = false;  // strictly right of a CCW edge
  }
  if (inside) return q;
  Eigen::Vector2d best = poly[0];
  double bestD = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < m; ++i) {
    const Eigen::Vector2d c = closestOnSegment(poly[i], poly[(i + 1) % m], q);
    const double d = (c - q).squaredNorm();
    if (d < bestD) {
      bestD = d;
      best = c;
    }
  }
  return best;
}

}  // namespace duet

// Duet - support polygon. See support_polygon.h.
// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/support_polygon.h"

#include <algorithm>
#include <limits>

namespace duet {

std::vector<int> convexHullIndices2d(const std::vector<Eigen::Vector2d>& pts) {
  const size_t n = pts.size();
  if (n == 0) return {};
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

// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/prop_shape.h"

#include <algorithm>
#include <cmath>

namespace duet {

constexpr int kSegmentSamples = 9;     // along a capsule's axis, before refining around the best
constexpr int kProjectionSweeps = 64;  // Dykstra's sweeps over the hull's planes, at most (1e-9 m apart: done)

PropShape shapeFromCorners(const std::array<Eigen::Vector3d, 8>& corners,
                           const std::vector<std::array<double, 4>>& hull) {
  PropShape shape;
  shape.box = boxFromCorners(corners);
  for (const std::array<double, 4>& plane : hull) {
    Eigen::Vector3d n;
    for (int k = 0; k < 3; k++) n[k] = plane[k] / std::max(shape.box.length[k], 1e-12);
    const double m = n.norm();
    if (m < 1e-12) continue;
    shape.normal.push_back(n / m);
    shape.offset.push_back(plane[3] / m);
  }
  return shape;
}

// The hull's point nearest x (outside it), by Dykstra's alternating projections on its planes: exact
// at convergence (a box's orthogonal planes take one or two sweeps, a 12-sided cylinder's a few more).
Eigen::Vector3d projectOnHull(const PropShape& shape, const Eigen::Vector3d& x) {
  const size_t J = shape.normal.size();
  std::vector<Eigen::Vector3d> carry(J, Eigen::Vector3d::Zero());
  Eigen::Vector3d y = x;
  for (int sweep = 0; sweep < kProjectionSweeps; sweep++) {
    const Eigen::Vector3d start = y;
    for (size_t j = 0; j < J; j++) {
      const Eigen::Vector3d z = y + carry[j];
      const double over = shape.normal[j].dot(z) - shape.offset[j];
      y = over > 0 ? Eigen::Vector3d(z - over * shape.normal[j]) : z;
      carry[j] = z - y;
    }
    if ((y - start).squaredNorm() < 1e-18) break;
  }
  return y;
}

BoxPoint nearestShapePoint(const PropShape& shape, const Eigen::Vector3d& p) {
  if (shape.normal.empty()) return nearestBoxPoint(shape.box, p);
  const PropBox& box = shape.box;
  Eigen::Vector3d x;
  for (int k = 0; k < 3; k++) x[k] = (p - box.origin).dot(box.axis[k]);
  int face = 0;
  double d = -1e300;
  for (size_t j = 0; j < shape.normal.size(); j++) {
    const double dj = shape.normal[j].dot(x) - shape.offset[j];
    if (dj > d) {
      d = dj;
      face = int(j);
    }
  }
  const Eigen::Vector3d q = d > 0 ? projectOnHull(shape, x) : Eigen::Vector3d(x - d * shape.normal[face]);
  if (d > 0) d = (x - q).norm();  // the Euclidean distance, not the farthest plane's (short near edges)
  BoxPoint out;
  out.distance = d;
  out.face = 6 + face;
  for (int k = 0; k < 3; k++)
    out.fraction[k] = box.length[k] > 1e-12 ? std::clamp(q[k] / box.length[k], 0.0, 1.0) : 0.5;
  return out;
}

Eigen::Vector3d shapeNormal(const PropShape& shape, int face) {
  if (face < 6) return outwardNormal(shape.box, face);
  const Eigen::Vector3d& n = shape.normal[face - 6];
  return n[0] * shape.box.axis[0] + n[1] * shape.box.axis[1] + n[2] * shape.box.axis[2];
}

SegmentBoxPoint nearestSegmentShapePoint(const PropShape& shape, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  SegmentBoxPoint best{0, nearestShapePoint(shape, a)};
  auto tryAt = [&](double u) {
    const BoxPoint p = nearestShapePoint(shape, a + u * (b - a));
    if (p.distance < best.box.distance) best = {u, p};
  };
  for (int i = 1; i < kSegmentSamples; i++) tryAt(double(i) / (kSegmentSamples - 1));
  // the distance along a segment is convex outside and piecewise linear inside: bisect around the best
  double step = 0.5 / (kSegmentSamples - 1);
  for (int it = 0; it < 12; it++, step *= 0.5) {
    const double u0 = best.u;
    tryAt(std::max(0.0, u0 - step));
    tryAt(std::min(1.0, u0 + step));
  }
  return best;
}

}  // namespace duet

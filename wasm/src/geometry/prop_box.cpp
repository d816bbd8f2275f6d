// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/prop_box.h"

#include <algorithm>
#include <cmath>

namespace duet {

PropBox boxFromCorners(const std::array<Eigen::Vector3d, 8>& c) {
  PropBox box;
  box.origin = c[0];
  for (int k = 0; k < 3; k++) {
    const Eigen::Vector3d e = c[1 << k] - c[0];
    box.length[k] = e.norm();
    box.axis[k] = box.length[k] > 1e-12 ? Eigen::Vector3d(e / box.length[k]) : Eigen::Vector3d::Unit(k);
  }
  return box;
}

BoxPoint nearestBoxPoint(const PropBox& box, const Eigen::Vector3d& p) {
  BoxPoint out;
  double q[3], excess[3];
  bool inside = true;
  for (int k = 0; k < 3; k++) {
    q[k] = (p - box.origin).dot(box.axis[k]);
    excess[k] = q[k] < 0 ? -q[k] : std::max(0.0, q[k] - box.length[k]);
    inside = inside && excess[k] == 0;
  }
  auto fraction = [&](int k, double x) { return box.length[k] > 1e-12 ? x / box.length[k] : 0.5; };
  if (inside) {
    double best = 1e300;
    for (int k = 0; k < 3; k++)
      for (int side = 0; side < 2; side++) {
        const double d = side ? box.length[k] - q[k] : q[k];
        if (d < best) {
          best = d;
          out.face = 2 * k + side;
        }
      }
    out.distance = -best;
    for (int k = 0; k < 3; k++) out.fraction[k] = fraction(k, q[k]);
    out.fraction[out.face / 2] = out.face % 2;
    return out;
  }
  double sum = 0;
  int widest = 0;
  for (int k = 0; k < 3; k++) {
    sum += excess[k] * excess[k];
    if (excess[k] > excess[widest]) widest = k;
    out.fraction[k] = fraction(k, std::clamp(q[k], 0.0, box.length[k]));
  }
  out.distance = std::sqrt(sum);
  out.face = 2 * widest + (q[widest] > 0 ? 1 : 0);
  return out;
}

std::array<double, 8> cornerWeights(const std::array<double, 3>& s) {
  std::array<double, 8> w;
  for (int c = 0; c < 8; c++) {
    w[c] = 1;
    for (int k = 0; k < 3; k++) w[c] *= (c >> k) & 1 ? s[k] : 1 - s[k];
  }
  return w;
}

Eigen::Vector3d outwardNormal(const PropBox& box, int face) {
  return face % 2 ? box.axis[face / 2] : Eigen::Vector3d(-box.axis[face / 2]);
}

}  // namespace duet

// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/residuals.h"

namespace duet {

double boneResidual(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double l, Eigen::Vector3d* ja, Eigen::Vector3d* jb) {
  const Eigen::Vector3d d = a - b;
  const double n = d.norm();
  if (ja || jb) {
    const Eigen::Vector3d u = n > 1e-12 ? Eigen::Vector3d(d / n) : Eigen::Vector3d::Zero();
    if (ja) *ja = u;
    if (jb) *jb = -u;
  }
  return n - l;
}

double capsuleResidual(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d,
                       double u, double v, double s, Eigen::Matrix<double, 3, 4>* J) {
  const Eigen::Vector3d g = (a + u * (b - a)) - (c + v * (d - c));
  const double n = g.norm();
  const double r = n - s;
  if (J) {
    J->setZero();
    if (r < 0 && n > 1e-12) {
      const Eigen::Vector3d e = g / n;
      J->col(0) = (1 - u) * e;
      J->col(1) = u * e;
      J->col(2) = -(1 - v) * e;
      J->col(3) = -v * e;
    }
  }
  return std::min(0.0, r);
}

Eigen::Vector3d laplacianResidual(const Eigen::Vector3d& pj, const std::vector<Eigen::Vector3d>& neighbours,
                                  const std::vector<double>& weights, const Eigen::Vector3d& delta) {
  Eigen::Vector3d r = pj - delta;
  for (size_t k = 0; k < neighbours.size(); k++) r -= weights[k] * neighbours[k];
  return r;
}

Eigen::Vector3d accelerationResidual(const Eigen::Vector3d x[3], const Eigen::Vector3d ref[3], double h1, double h2, double a[3]) {
  const double c[3] = {2.0 / (h1 * (h1 + h2)), -2.0 / (h1 * h2), 2.0 / (h2 * (h1 + h2))};
  if (a) for (int k = 0; k < 3; k++) a[k] = c[k];
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; k++) r += c[k] * (x[k] - ref[k]);
  return r;
}

Eigen::Vector3d velocityResidual(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1, const Eigen::Vector3d& ref0,
                                 const Eigen::Vector3d& ref1, double h) {
  return ((x1 - ref1) - (x0 - ref0)) / h;
}

Eigen::Vector2d balanceResidual(const std::vector<Eigen::Vector3d>& p, const std::vector<double>& mass, const Eigen::Vector2d& cop) {
  Eigen::Vector2d g(0, 0);
  for (size_t i = 0; i < p.size(); i++) g += mass[i] * Eigen::Vector2d(p[i].x(), p[i].z());
  return g - cop;
}

}  // namespace duet

// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/terms/temporal_terms.h"

namespace duet {
namespace {
// The displacement's origin: the naive retarget N (the input in each character's scaled frame;
// the input itself at scale 1), so a scaled character keeps its input's detail at its own size.
const double* naive(const ProblemState& s, int f, int v) { return &s.ctx.targets->naive[(size_t(f) * s.V + v) * 3]; }

bool touchesFree(const ProblemState& s, int first, int count) {
  for (int t = first; t < first + count; t++)
    if (s.nodes[t].free) return true;
  return false;
}
}  // namespace

void AccelerationTerm::addConstant(const ProblemState& s, NormalEquations& eq) const {
  for (int t = 1; t + 1 < int(s.nodes.size()); t++) {
    if (!touchesFree(s, t - 1, 3)) continue;
    const double h1 = s.frameOf(t) - s.frameOf(t - 1), h2 = s.frameOf(t + 1) - s.frameOf(t);
    double a[3];
    coefficients(h1, h2, a);
    const double w = w_ * 0.5 * (h1 + h2);
    for (int v = 0; v < s.V; v++) {
      Coef kk[3] = {{t - 1, v, a[0]}, {t, v, a[1]}, {t + 1, v, a[2]}};
      double r[3] = {0, 0, 0};
      for (int q = 0; q < 3; q++) {
        const double* ref = naive(s, s.frameOf(t - 1 + q), v);
        for (int c = 0; c < 3; c++) r[c] += a[q] * ref[c];
      }
      eq.add(s, kk, 3, w, r);
    }
  }
}

double AccelerationTerm::energy(const ProblemState& s) const {
  double e = 0;
  for (int t = 1; t + 1 < int(s.nodes.size()); t++) {
    if (!touchesFree(s, t - 1, 3)) continue;
    const double h1 = s.frameOf(t) - s.frameOf(t - 1), h2 = s.frameOf(t + 1) - s.frameOf(t);
    double a[3];
    coefficients(h1, h2, a);
    for (int v = 0; v < s.V; v++) {
      Eigen::Vector3d r = Eigen::Vector3d::Zero();
      for (int q = 0; q < 3; q++)
        r += a[q] * (s.at(t - 1 + q, v) - Eigen::Vector3d(naive(s, s.frameOf(t - 1 + q), v)));
      e += w_ * 0.5 * (h1 + h2) * r.squaredNorm();
    }
  }
  return e;
}

void VelocityTerm::addConstant(const ProblemState& s, NormalEquations& eq) const {
  if (w_ <= 0) return;
  for (int t = 1; t < int(s.nodes.size()); t++) {
    if (!touchesFree(s, t - 1, 2)) continue;
    const double h = s.frameOf(t) - s.frameOf(t - 1);
    for (int v = 0; v < s.V; v++) {
      Coef kk[2] = {{t - 1, v, -1.0 / h}, {t, v, 1.0 / h}};
      const double* r0 = naive(s, s.frameOf(t - 1), v);
      const double* r1 = naive(s, s.frameOf(t), v);
      const double r[3] = {(r1[0] - r0[0]) / h, (r1[1] - r0[1]) / h, (r1[2] - r0[2]) / h};
      eq.add(s, kk, 2, w_ * h, r);
    }
  }
}

double VelocityTerm::energy(const ProblemState& s) const {
  if (w_ <= 0) return 0;
  double e = 0;
  for (int t = 1; t < int(s.nodes.size()); t++) {
    if (!touchesFree(s, t - 1, 2)) continue;
    const double h = s.frameOf(t) - s.frameOf(t - 1);
    for (int v = 0; v < s.V; v++) {
      const Eigen::Vector3d d0 = s.at(t - 1, v) - Eigen::Vector3d(naive(s, s.frameOf(t - 1), v));
      const Eigen::Vector3d d1 = s.at(t, v) - Eigen::Vector3d(naive(s, s.frameOf(t), v));
      e += w_ * h * ((d1 - d0) / h).squaredNorm();
    }
  }
  return e;
}

}  // namespace duet

// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/terms/rig_shape_term.h"

#include <Eigen/LU>
#include <Eigen/SVD>

#include "solver/targets.h"

namespace duet {
namespace {
// k_i: the user's scale of a point's segment (the scale its rig bones grow by, scale-rig.js)
double pointScale(const Settings& st, int character, int segment) {
  double k = character < int(st.scale.size()) ? st.scale[character] : 1.0;
  if (character < int(st.segmentScale.size()) && segment >= 0 && segment < kSegmentCount)
    k *= st.segmentScale[character][segment];
  return k;
}
Eigen::Vector3d offsetOf(const ShapePoint& p) { return {p.offset[0], p.offset[1], p.offset[2]}; }
}  // namespace

// Kabsch: A = U S V^T, R = U diag(1, 1, det(U V^T)) V^T. One or two collinear points leave the
// turn about their line free; any such R has the same energy.
Eigen::Matrix3d bestRotation(const Eigen::Matrix3d& A) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

void RigShapeTerm::addConstant(const ProblemState& s, NormalEquations& eq) const {
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    for (const ShapeCluster& c : s.ctx.scene->shapeClusters)
      for (const ShapePoint& p : c.points) {
        Coef kk[2] = {{t, p.vertex, 1.0}, {t, c.root, -1.0}};
        eq.add(s, kk, 2, w_, nullptr);
      }
  }
}

void RigShapeTerm::localStep(const ProblemState& s, LocalStep& step) {
  const std::vector<ShapeCluster>& clusters = s.ctx.scene->shapeClusters;
  const Settings& st = *s.ctx.settings;
  target_.clear();
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    for (const ShapeCluster& c : clusters) {
      const Eigen::Vector3d root = s.at(t, c.root);
      Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
      for (const ShapePoint& p : c.points)
        A.noalias() += (s.at(t, p.vertex) - root) * (pointScale(st, c.character, p.segment) * offsetOf(p)).transpose();
      const Eigen::Matrix3d R = bestRotation(A);
      for (const ShapePoint& p : c.points) {
        const Eigen::Vector3d r = R * (pointScale(st, c.character, p.segment) * offsetOf(p));
        target_.push_back(r);
        step.eq.scatter(s, t, p.vertex, w_, r.data());
        step.eq.scatter(s, t, c.root, -w_, r.data());
      }
    }
  }
}

double RigShapeTerm::energy(const ProblemState& s) const {
  double e = 0;
  size_t k = 0;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    for (const ShapeCluster& c : s.ctx.scene->shapeClusters)
      for (const ShapePoint& p : c.points) {
        if (k >= target_.size()) return e;  // before the first local step: nothing to measure against
        e += w_ * (s.at(t, p.vertex) - s.at(t, c.root) - target_[k++]).squaredNorm();
      }
  }
  return e;
}

}  // namespace duet

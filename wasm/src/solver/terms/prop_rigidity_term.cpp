// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/terms/prop_rigidity_term.h"

#include "solver/terms/distance_terms.h"

namespace duet {
namespace {
// calls f(a, b) for every pair of points of every moving prop
template <class F>
void forEachPair(const SceneInput& sc, F f) {
  for (const Prop& p : sc.props) {
    if (p.fixed) continue;
    for (size_t i = 0; i < p.points.size(); i++)
      for (size_t j = i + 1; j < p.points.size(); j++) f(p.points[i], p.points[j]);
  }
}

double referenceDistance(const ProblemState& s, int f, int a, int b) {
  return (Eigen::Vector3d(s.reference(f, a)) - Eigen::Vector3d(s.reference(f, b))).norm();
}
}  // namespace

void PropRigidityTerm::addConstant(const ProblemState& s, NormalEquations& eq) const {
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    forEachPair(*s.ctx.scene, [&](int va, int vb) {
      Coef kk[2] = {{t, va, 1.0}, {t, vb, -1.0}};
      eq.add(s, kk, 2, w_, nullptr);
    });
  }
}

void PropRigidityTerm::localStep(const ProblemState& s, LocalStep& step) {
  const Targets& tg = *s.ctx.targets;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    const int f = s.frameOf(t);
    forEachPair(*s.ctx.scene, [&](int va, int vb) {
      Eigen::Vector3d dir = s.at(t, va) - s.at(t, vb);
      double len = dir.norm();
      if (len < 1e-9) {  // collapsed: the reference's direction
        dir = Eigen::Vector3d(s.reference(f, va)) - Eigen::Vector3d(s.reference(f, vb));
        len = std::max(dir.norm(), 1e-9);
      }
      const double l = referenceDistance(s, f, va, vb) * step.morphed(tg.vertexScale[va]);
      const Eigen::Vector3d r = dir * (l / len);
      step.eq.scatter(s, t, va, w_, r.data());
      step.eq.scatter(s, t, vb, -w_, r.data());
      step.linearise([&] { return Directional{{{t, va, 1.0}, {t, vb, -1.0}}, 2, w_, dir / len}; });
    });
  }
}

double PropRigidityTerm::energy(const ProblemState& s) const {
  double e = 0;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    const int f = s.frameOf(t);
    forEachPair(*s.ctx.scene, [&](int va, int vb) {
      const double l = referenceDistance(s, f, va, vb) * s.ctx.targets->vertexScale[va];
      const double r = distanceResidual(s.at(t, va), s.at(t, vb), l);
      e += w_ * r * r;
    });
  }
  return e;
}

}  // namespace duet

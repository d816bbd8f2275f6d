// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/terms/distance_terms.h"

#include <algorithm>

namespace duet {

// the factor a contact's reference distance is kept at: its two vertices' user scales
static double contactScale(const Targets& t, const Preprocessed::Contact& c) {
  return 0.5 * (t.contactScale[c.a] + t.contactScale[c.b]);
}

double distanceResidual(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double l, Eigen::Vector3d* n) {
  const Eigen::Vector3d d = a - b;
  const double len = d.norm();
  if (n) *n = len > 1e-12 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::Zero();
  return len - l;
}

void BoneTerm::addConstant(const ProblemState& s, NormalEquations& eq) const {
  const std::vector<Bone>& bones = s.ctx.scene->bones;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    for (size_t i = 0; i < bones.size(); i++) {
      Coef kk[2] = {{t, bones[i].a, 1.0}, {t, bones[i].b, -1.0}};
      eq.add(s, kk, 2, w_ * s.ctx.pre->boneWeight[i], nullptr);
    }
  }
}

void BoneTerm::localStep(const ProblemState& s, LocalStep& step) {
  const Preprocessed& pre = *s.ctx.pre;
  const Targets& tg = *s.ctx.targets;
  const std::vector<Bone>& bones = s.ctx.scene->bones;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    const int f = s.frameOf(t);
    for (size_t i = 0; i < bones.size(); i++) {
      const Bone& bone = bones[i];
      Eigen::Vector3d dir = s.at(t, bone.a) - s.at(t, bone.b);
      double len = dir.norm();
      if (len < 1e-9) {  // a collapsed bone takes the reference's direction
        dir = Eigen::Vector3d(s.reference(f, bone.a)) - Eigen::Vector3d(s.reference(f, bone.b));
        len = std::max(dir.norm(), 1e-9);
      }
      const double l = pre.boneLength[i] + step.mu * (tg.boneLength[i] - pre.boneLength[i]);
      const Eigen::Vector3d r = dir * (l / len);
      const double w = w_ * pre.boneWeight[i];
      step.eq.scatter(s, t, bone.a, w, r.data());
      step.eq.scatter(s, t, bone.b, -w, r.data());
      step.linearise({{{t, bone.a, 1.0}, {t, bone.b, -1.0}}, 2, w, dir / len});
    }
  }
}

double BoneTerm::energy(const ProblemState& s) const {
  const std::vector<Bone>& bones = s.ctx.scene->bones;
  double e = 0;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    for (size_t i = 0; i < bones.size(); i++) {
      const double r = distanceResidual(s.at(t, bones[i].a), s.at(t, bones[i].b), s.ctx.targets->boneLength[i]);
      e += w_ * s.ctx.pre->boneWeight[i] * r * r;
    }
  }
  return e;
}

void ContactTerm::addConstant(const ProblemState& s, NormalEquations& eq) const {
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    for (const Preprocessed::Contact& c : s.ctx.pre->contacts[s.frameOf(t)]) {
      Coef kk[2] = {{t, c.a, 1.0}, {t, c.b, -1.0}};
      eq.add(s, kk, 2, w_ * c.weight, nullptr);
    }
  }
}

void ContactTerm::localStep(const ProblemState& s, LocalStep& step) {
  const Targets& tg = *s.ctx.targets;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    for (const Preprocessed::Contact& c : s.ctx.pre->contacts[s.frameOf(t)]) {
      const double w = w_ * c.weight;
      Eigen::Vector3d dir = s.at(t, c.a) - s.at(t, c.b);
      const double len = dir.norm();
      if (len < 1e-9) continue;  // no direction to hold the distance along
      const double target = c.distance * step.morphed(contactScale(tg, c));
      const Eigen::Vector3d r = dir * (target / len);
      step.eq.scatter(s, t, c.a, w, r.data());
      step.eq.scatter(s, t, c.b, -w, r.data());
      step.linearise({{{t, c.a, 1.0}, {t, c.b, -1.0}}, 2, w, dir / len});
    }
  }
}

double ContactTerm::energy(const ProblemState& s) const {
  double e = 0;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    for (const Preprocessed::Contact& c : s.ctx.pre->contacts[s.frameOf(t)]) {
      const double target = c.distance * contactScale(*s.ctx.targets, c);
      const double r = distanceResidual(s.at(t, c.a), s.at(t, c.b), target);
      e += w_ * c.weight * r * r;
    }
  }
  return e;
}

}  // namespace duet

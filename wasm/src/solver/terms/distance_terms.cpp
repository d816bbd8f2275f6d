// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/terms/distance_terms.h"

#include <algorithm>

#include "solver/terms/capsule_term.h"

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
      step.linearise([&] { return Directional{{{t, bone.a, 1.0}, {t, bone.b, -1.0}}, 2, w, dir / len}; });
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

ContactTerm::BoneAdjacency ContactTerm::adjacencyOf(const ProblemState& s) {
  const std::vector<Bone>& bones = s.ctx.scene->bones;
  BoneAdjacency adj;
  adj.vertexBones.resize(s.V);
  for (size_t i = 0; i < bones.size(); i++) {
    adj.vertexBones[bones[i].a].push_back(int(i));
    adj.vertexBones[bones[i].b].push_back(int(i));
  }
  adj.checked.assign(bones.size() * bones.size(), 0);
  for (const auto& [i, j] : s.ctx.pre->capsulePairs)
    adj.checked[i * bones.size() + j] = adj.checked[j * bones.size() + i] = 1;
  return adj;
}

bool ContactTerm::radiiDiffer(const SceneInput& scene) {
  return std::any_of(scene.bones.begin(), scene.bones.end(),
                     [](const Bone& b) { return b.captureRadius >= 0 && b.captureRadius != b.radius; });
}

const ContactTerm::BoneAdjacency& ContactTerm::adjacency(const ProblemState& s) const {
  if (adjacency_.vertexBones.empty()) adjacency_ = adjacencyOf(s);
  return adjacency_;
}

double ContactTerm::capsuleGap(const ProblemState& s, const BoneAdjacency& adj, const Preprocessed::Contact& c, int f,
                               double mu) {
  if (c.a >= int(adj.vertexBones.size()) || c.b >= int(adj.vertexBones.size())) return 0;
  const size_t B = s.ctx.scene->bones.size();
  double gap = 0;
  for (int i : adj.vertexBones[c.a])
    for (int j : adj.vertexBones[c.b]) {
      if (!adj.checked[size_t(i) * B + j]) continue;
      double reference = 0;
      const double allowed = allowedPairDistance(s, mu, i, j, f, &reference);
      gap = std::max(gap, allowed - reference);
    }
  return gap;
}

void ContactTerm::prepareGaps(const ProblemState& s, double mu) {
  if (!gapsOn(s) || mu == gapMu_) return;
  const BoneAdjacency& adj = adjacency(s);
  gap_.resize(s.blocks());
  for (int b = 0; b < s.blocks(); b++) {
    const int f = s.frameOf(s.blockNode[b]);
    gap_[b].clear();
    for (const Preprocessed::Contact& c : s.ctx.pre->contacts[f]) gap_[b].push_back(capsuleGap(s, adj, c, f, mu));
  }
  gapMu_ = mu;
}

void ContactTerm::localStep(const ProblemState& s, LocalStep& step) {
  const Targets& tg = *s.ctx.targets;
  prepareGaps(s, step.mu);
  const bool gaps = gapsOn(s);
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    const std::vector<Preprocessed::Contact>& contacts = s.ctx.pre->contacts[s.frameOf(t)];
    for (size_t k = 0; k < contacts.size(); k++) {
      const Preprocessed::Contact& c = contacts[k];
      const double w = w_ * c.weight;
      Eigen::Vector3d dir = s.at(t, c.a) - s.at(t, c.b);
      const double len = dir.norm();
      if (len < 1e-9) continue;  // no direction to hold the distance along
      const double scaled = c.distance * step.morphed(contactScale(tg, c));
      const double target = gaps ? scaled + gap_[b][k] : scaled;
      const Eigen::Vector3d r = dir * (target / len);
      step.eq.scatter(s, t, c.a, w, r.data());
      step.eq.scatter(s, t, c.b, -w, r.data());
      step.linearise([&] { return Directional{{{t, c.a, 1.0}, {t, c.b, -1.0}}, 2, w, dir / len}; });
    }
  }
}

double ContactTerm::energy(const ProblemState& s) const {
  // the gaps of the last local step at the full morph, else (before one) computed here
  const bool gaps = gapsOn(s), cached = gapMu_ == 1.0 && int(gap_.size()) == s.blocks();
  double e = 0;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    const int f = s.frameOf(t);
    const std::vector<Preprocessed::Contact>& contacts = s.ctx.pre->contacts[f];
    for (size_t k = 0; k < contacts.size(); k++) {
      const Preprocessed::Contact& c = contacts[k];
      const double gap = !gaps ? 0.0 : cached ? gap_[b][k] : capsuleGap(s, adjacency(s), c, f, 1.0);
      const double target = c.distance * contactScale(*s.ctx.targets, c) + gap;
      const double r = distanceResidual(s.at(t, c.a), s.at(t, c.b), target);
      e += w_ * c.weight * r * r;
    }
  }
  return e;
}

}  // namespace duet

// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/terms/point_terms.h"

#include <cmath>
#include <cstdlib>

namespace duet {
namespace {
Eigen::Vector3d point(const double* p) { return {p[0], p[1], p[2]}; }

// The edit's weight at frame f (0 outside its fades).
double editWeight(const PositionEdit& e, double defaultWeight, int f) {
  const int d = f - e.frame;
  const int fade = d < 0 ? e.fadeIn : e.fadeOut;
  if (std::abs(d) > fade) return 0;
  const double phi = 1.0 - double(std::abs(d)) / double(fade + 1);
  return (e.weight > 0 ? e.weight : defaultWeight) * phi;
}
}  // namespace

void LayoutTerm::addConstant(const ProblemState& s, NormalEquations& eq) const {
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    for (const CharacterInfo& ch : s.ctx.scene->characters) {
      Coef kk[1] = {{t, ch.root, 1.0}};
      eq.add(s, kk, 1, w_, nullptr);
    }
  }
}

void LayoutTerm::localStep(const ProblemState& s, LocalStep& step) {
  const SceneInput& sc = *s.ctx.scene;
  const FrameArray& naive = s.ctx.targets->naive;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    const int f = s.frameOf(t);
    for (const CharacterInfo& ch : sc.characters) {
      double r[3];
      for (int c = 0; c < 3; c++) {
        const size_t o = (size_t(f) * s.V + ch.root) * 3 + c;
        r[c] = sc.positions[o] + step.mu * (naive[o] - sc.positions[o]);
      }
      step.eq.scatter(s, t, ch.root, w_, r);
    }
  }
}

double LayoutTerm::energy(const ProblemState& s) const {
  double e = 0;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    const int f = s.frameOf(t);
    for (const CharacterInfo& ch : s.ctx.scene->characters)
      e += w_ * (s.at(t, ch.root) - point(&s.ctx.targets->naive[(size_t(f) * s.V + ch.root) * 3])).squaredNorm();
  }
  return e;
}

void ApproachTerm::addConstant(const ProblemState& s, NormalEquations& eq) const {
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    for (const Targets::Approach& ap : s.ctx.targets->approach[s.frameOf(t)]) {
      Coef kk[1] = {{t, ap.vertex, 1.0}};
      eq.add(s, kk, 1, w_ * ap.weight, ap.target);
    }
  }
}

double ApproachTerm::energy(const ProblemState& s) const {
  double e = 0;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    for (const Targets::Approach& ap : s.ctx.targets->approach[s.frameOf(t)])
      e += w_ * ap.weight * (s.at(t, ap.vertex) - point(ap.target)).squaredNorm();
  }
  return e;
}

void EditTerm::appendKey(const ProblemState& s, std::string& key) const {
  WeightedTerm::appendKey(s, key);
  const int lo = s.nodes.front().frame, hi = s.nodes.back().frame;
  for (const PositionEdit& e : *edits_) {
    if (e.frame + e.fadeOut < lo || e.frame - e.fadeIn > hi) continue;  // no share in this problem
    for (double v : {double(e.vertex), double(e.frame), double(e.fadeIn), double(e.fadeOut), e.weight})
      appendNumber(key, v);
  }
}

void EditTerm::addConstant(const ProblemState& s, NormalEquations& eq) const {
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    for (const PositionEdit& e : *edits_) {
      const double w = editWeight(e, w_, s.frameOf(t));
      if (w == 0) continue;
      Coef kk[1] = {{t, e.vertex, 1.0}};
      eq.add(s, kk, 1, w, e.target.data());
    }
  }
}

double EditTerm::energy(const ProblemState& s) const {
  double e = 0;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    for (const PositionEdit& ed : *edits_)
      e += editWeight(ed, w_, s.frameOf(t)) * (s.at(t, ed.vertex) - point(ed.target.data())).squaredNorm();
  }
  return e;
}

}  // namespace duet

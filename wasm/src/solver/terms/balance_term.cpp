// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/terms/balance_term.h"

#include <algorithm>

#include "geometry/support_polygon.h"
#include "solver/prop_support.h"

namespace duet {
namespace {

Eigen::Vector2d centreOfGravity(const ProblemState& s, int t, int character) {
  Eigen::Vector2d cog(0, 0);
  for (auto [v, w] : s.ctx.pre->massWeights[character]) cog += w * Eigen::Vector2d(s.pos(t, v)[0], s.pos(t, v)[2]);
  return cog;
}
}  // namespace

void BalanceTerm::localStep(const ProblemState& s, LocalStep& step) {
  if (!on_) return;
  const SceneInput& sc = *s.ctx.scene;
  const Preprocessed& pre = *s.ctx.pre;
  const Targets& tg = *s.ctx.targets;
  active_.resize(s.blocks());
  std::vector<Coef> k;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    const int f = s.frameOf(t);
    for (size_t ch = 0; ch < sc.characters.size(); ch++) {
      std::vector<Eigen::Vector2d> pts;
      for (const Foot& foot : sc.characters[ch].feet) {
        for (int v : {foot.ankle, foot.toe}) {
          if (v < 0 || !tg.planted[size_t(f) * s.V + v]) continue;
          const double* p = s.pos(t, v);
          for (int sx : {-1, 1})
            for (int sz : {-1, 1}) pts.emplace_back(p[0] + sx * kFootHalfWidth, p[2] + sz * kFootHalfWidth);
        }
      }
      for (int v : restingVertices(sc, int(ch), f)) pts.emplace_back(s.pos(t, v)[0], s.pos(t, v)[2]);  // a seat
      if (pts.empty() || pre.massWeights[ch].empty()) continue;
      const auto poly = supportPolygon(pts);
      const Eigen::Vector2d cog = centreOfGravity(s, t, int(ch));
      const Eigen::Vector2d cop = closestPointInPolygon(poly, cog);
      std::vector<Active>& active = active_[b];
      auto found = std::find_if(active.begin(), active.end(), [&](const Active& a) { return a.character == int(ch); });
      const bool outside = (cop - cog).norm() >= 1e-6;
      if (found == active.end() && !outside) continue;
      if (found == active.end()) found = active.insert(active.end(), {int(ch), cop});
      found->cop = cop;
      if (outside) step.activeBalance++;
      k.clear();
      for (auto [v, w] : pre.massWeights[ch]) k.push_back({t, v, w});
      const double r[3] = {cop.x(), 0.0, cop.y()};
      step.eq.add(s, k.data(), int(k.size()), w_, r, 1 | 4);
      const int64_t key = -1 - (int64_t(b) * int64_t(sc.characters.size()) + int64_t(ch));
      step.extra->push_back({k, w_, 1 | 4, key});
    }
  }
}

double BalanceTerm::energy(const ProblemState& s) const {
  double e = 0;
  for (size_t b = 0; b < active_.size(); b++)
    for (const Active& a : active_[b])
      e += w_ * (centreOfGravity(s, s.blockNode[b], a.character) - a.cop).squaredNorm();
  return e;
}

}  // namespace duet

// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/terms/pin_contact_term.h"

#include "solver/terms/distance_terms.h"

namespace duet {

double pinWeight(const PinContact& p, double defaultWeight, int f) {
  const int k = f < p.from ? p.from - f : (f > p.to ? f - p.to : 0);
  const int fade = f < p.from ? p.fadeIn : p.fadeOut;
  if (k > fade) return 0;
  const double phi = 1.0 - double(k) / double(fade + 1);
  return (p.weight > 0 ? p.weight : defaultWeight) * phi;
}

double PinContactTerm::pinDistance(const ProblemState& s, const PinContact& p, int f, double mu) const {
  if (p.distance > 0) return p.distance;
  const Eigen::Vector3d a(s.reference(f, p.a)), b(s.reference(f, p.b));
  const Targets& tg = *s.ctx.targets;
  const double scale = 0.5 * (tg.contactScale[p.a] + tg.contactScale[p.b]);
  return (a - b).norm() * (1.0 + mu * (scale - 1.0));
}

void PinContactTerm::appendKey(const ProblemState& s, std::string& key) const {
  WeightedTerm::appendKey(s, key);
  const int lo = s.nodes.front().frame, hi = s.nodes.back().frame;
  for (const PinContact& p : *pins_) {
    if (p.to + p.fadeOut < lo || p.from - p.fadeIn > hi) continue;  // no share in this problem
    for (double v :
         {double(p.a), double(p.b), double(p.from), double(p.to), double(p.fadeIn), double(p.fadeOut), p.weight})
      appendNumber(key, v);
  }
}

void PinContactTerm::addConstant(const ProblemState& s, NormalEquations& eq) const {
  forEachPinRow(s, [&](int t, int, const PinContact& p, double w) {
    Coef kk[2] = {{t, p.a, 1.0}, {t, p.b, -1.0}};
    eq.add(s, kk, 2, w, nullptr);
  });
}

void PinContactTerm::localStep(const ProblemState& s, LocalStep& step) {
  forEachPinRow(s, [&](int t, int f, const PinContact& p, double w) {
    const Eigen::Vector3d dir = s.at(t, p.a) - s.at(t, p.b);
    const double len = dir.norm();
    if (len < 1e-9) return;  // no direction to hold the distance along
    const Eigen::Vector3d r = dir * (pinDistance(s, p, f, step.mu) / len);
    step.eq.scatter(s, t, p.a, w, r.data());
    step.eq.scatter(s, t, p.b, -w, r.data());
    step.linearise([&] { return Directional{{{t, p.a, 1.0}, {t, p.b, -1.0}}, 2, w, dir / len}; });
  });
}

double PinContactTerm::energy(const ProblemState& s) const {
  double e = 0;
  forEachPinRow(s, [&](int t, int f, const PinContact& p, double w) {
    const double r = distanceResidual(s.at(t, p.a), s.at(t, p.b), pinDistance(s, p, f, 1.0));
    e += w * r * r;
  });
  return e;
}

}  // namespace duet

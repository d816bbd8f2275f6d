// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/terms/capsule_term.h"

#include <algorithm>

#include "solver/capsules.h"

namespace duet {
namespace {
// closest points of an active pair move when others are this much closer (metres), at most so
// many times per pair and problem (each move is a new term: a Woodbury column or a refactorisation)
constexpr double kMoveSlack = 0.005;
constexpr int kMaxMoves = 8;
// the separation pass (separation.h) is after the last millimetres: its pairs' points follow closer
constexpr double kSeparatingMoveSlack = 0.0005;
constexpr int kSeparatingMaxMoves = 32;
}  // namespace

CapsuleTerm::CapsuleTerm(const Settings& st)
    : WeightedTerm(st.weights.collision),
      between_(st.separating ? st.weights.separation : st.weights.collision),
      moveSlack_(st.separating ? kSeparatingMoveSlack : kMoveSlack),
      maxMoves_(st.separating ? kSeparatingMaxMoves : kMaxMoves),
      on_(st.collisions) {}

// s: the capsules' radius sum less the capture's own overlap of the pair at this frame
double allowedCapsuleDistance(double radiusSum, double captureRadiusSum, double referenceDistance) {
  return std::max(0.0, radiusSum - std::max(0.0, captureRadiusSum - referenceDistance));
}

double allowedPairDistance(const ProblemState& s, double mu, int i, int j, int f, double* referenceDistance) {
  const Targets& tg = *s.ctx.targets;
  const Bone &P = s.ctx.scene->bones[i], &Q = s.ctx.scene->bones[j];
  auto morphed = [mu](double scale) { return 1.0 + mu * (scale - 1.0); };
  const Eigen::Vector3d ra(s.reference(f, P.a)), rb(s.reference(f, P.b)), rc(s.reference(f, Q.a)),
      rd(s.reference(f, Q.b));
  const double dref = closestSegmentPoints(ra, rb, rc, rd).distance;
  // never closer than the capture has the pair at this frame, with its own capsules: the
  // capsule model is fatter than real limbs, and limbs the capture has in contact overlap by
  // centimetres, which the contact term and the Laplacian keep; held at the grown distance
  // (d_ref times the pair's scale above 1) such pairs fought both (the demo's embrace). A
  // shrunk pair may come as close as its scaled distance (the bones scale it, not the radii).
  const double pairScale = 0.5 * (morphed(tg.boneScale[i]) + morphed(tg.boneScale[j]));
  const double ri = morphed(tg.radiusScale[i]) * P.radius, rj = morphed(tg.radiusScale[j]) * Q.radius;
  const double qi = morphed(tg.radiusScale[i]) * (P.captureRadius < 0 ? P.radius : P.captureRadius);
  const double qj = morphed(tg.radiusScale[j]) * (Q.captureRadius < 0 ? Q.radius : Q.captureRadius);
  if (referenceDistance) *referenceDistance = dref * std::min(1.0, pairScale);
  return allowedCapsuleDistance(ri + rj, qi + qj, dref * std::min(1.0, pairScale));
}

void CapsuleTerm::localStep(const ProblemState& s, LocalStep& step) {
  if (!on_ || (step.iteration == 0 && s.startsFromReference)) return;
  const SceneInput& sc = *s.ctx.scene;
  const Preprocessed& pre = *s.ctx.pre;
  const Targets& tg = *s.ctx.targets;
  const std::vector<Bone>& bones = sc.bones;
  active_.resize(s.blocks());
  activeIndex_.resize(s.blocks());
  boxPairs_.resize(s.blocks());
  if (pairOf_.size() != bones.size() * bones.size()) pairOf_ = pairIndex(int(bones.size()), pre.capsulePairs);
  radius_.resize(bones.size());
  for (size_t i = 0; i < bones.size(); i++) radius_[i] = step.morphed(tg.radiusScale[i]) * bones[i].radius;
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    const int f = s.frameOf(t);
    capsuleBoxes(bones, s.pos(t, 0), radius_, boxLo_, boxHi_);
    std::vector<Active>& active = active_[b];
    std::vector<int>& activeIndex = activeIndex_[b];
    activeIndex.resize(pre.capsulePairs.size(), -1);
    // the pairs to look at, in pair order (the order their rows are added in): the active ones
    // and those whose boxes overlap
    visit_.clear();
    boxPairs_[b].overlapping(boxLo_, boxHi_, pairOf_, pre.capsulePairs, visit_, sweepOrder_);
    for (const Active& q : active) visit_.push_back(q.pair);
    std::sort(visit_.begin(), visit_.end());
    visit_.erase(std::unique(visit_.begin(), visit_.end()), visit_.end());
    for (const int pi : visit_) {
      const auto [i, j] = pre.capsulePairs[pi];
      const bool wasActive = activeIndex[pi] >= 0;
      const Bone &P = bones[i], &Q = bones[j];
      const double ri = radius_[i], rj = radius_[j];
      const Eigen::Vector3d a = s.at(t, P.a), bb = s.at(t, P.b), c = s.at(t, Q.a), d = s.at(t, Q.b);
      const SegmentClosest cl = closestSegmentPoints(a, bb, c, d);
      if (!wasActive && cl.distance >= ri + rj) continue;
      const double allowed = allowedPairDistance(s, step.mu, i, j, f);
      if (!wasActive && cl.distance >= allowed) continue;
      if (!wasActive) {
        activeIndex[pi] = int(active.size());
        active.push_back({int(pi), cl.u, cl.v, allowed, 0});
      }
      Active* const found = &active[activeIndex[pi]];
      found->allowed = allowed;
      if (wasActive && cl.distance < allowed && found->moves < maxMoves_) {
        const Eigen::Vector3d held = a + found->u * (bb - a) - (c + found->v * (d - c));
        if (held.norm() - cl.distance > moveSlack_) {
          found->u = cl.u;
          found->v = cl.v;
          found->moves++;
        }
      }
      const double u = found->u, v = found->v;
      const Eigen::Vector3d pa = a + u * (bb - a), pb = c + v * (d - c);
      Eigen::Vector3d n = pa - pb;
      const double dist = n.norm();
      if (dist < 1e-9) continue;  // no separating direction: leave it to the mesh
      n /= dist;
      const double sep = std::max(dist, allowed);
      if (dist < allowed) step.activeCollisions++;
      Coef kk[4] = {{t, P.a, 1 - u}, {t, P.b, u}, {t, Q.a, -(1 - v)}, {t, Q.b, -v}};
      const Eigen::Vector3d r = sep * n;
      const double w = P.character == Q.character ? w_ : between_;
      step.eq.add(s, kk, 4, w, r.data());
      const int64_t key = (int64_t(found->moves) * s.blocks() + b) * int64_t(pre.capsulePairs.size()) + int64_t(pi);
      step.extra->push_back({std::vector<Coef>(kk, kk + 4), w, 7, key});
      step.linearise([&] { return Directional{{kk[0], kk[1], kk[2], kk[3]}, 4, w, n}; });
    }
  }
}

double CapsuleTerm::energy(const ProblemState& s) const {
  double e = 0;
  const std::vector<Bone>& bones = s.ctx.scene->bones;
  for (size_t b = 0; b < active_.size(); b++) {
    const int t = s.blockNode[b];
    for (const Active& q : active_[b]) {
      const auto [i, j] = s.ctx.pre->capsulePairs[q.pair];
      const Bone &P = bones[i], &Q = bones[j];
      const Eigen::Vector3d pa = s.at(t, P.a) + q.u * (s.at(t, P.b) - s.at(t, P.a));
      const Eigen::Vector3d pb = s.at(t, Q.a) + q.v * (s.at(t, Q.b) - s.at(t, Q.a));
      const double dist = (pa - pb).norm();
      if (dist < 1e-9 || dist >= q.allowed) continue;
      e += (P.character == Q.character ? w_ : between_) * (q.allowed - dist) * (q.allowed - dist);
    }
  }
  return e;
}

}  // namespace duet

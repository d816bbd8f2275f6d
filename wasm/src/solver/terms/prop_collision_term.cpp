// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/terms/prop_collision_term.h"

#include <algorithm>

#include "geometry/prop_shape.h"

namespace duet {
namespace {
constexpr int kMaxSlots = 3;           // points of contact held per capsule and prop
constexpr double kSlotSpacing = 0.15;  // along the capsule (u), between two of them
constexpr double kSlotReach = 0.03;    // metres on the box: a point slid further is a new contact

template <class P>
PropShape shapeOf(const Prop& prop, P position) {
  std::array<Eigen::Vector3d, 8> c;
  for (int k = 0; k < 8; k++) c[k] = position(prop.points[k]);
  return shapeFromCorners(c, prop.hull);
}

// c - q, the box point blended from the corners, and the coefficients of that linear form
struct Gap {
  Eigen::Vector3d g;
  Coef coefs[kMaxDirectionalCoefs];
  int count = 0;
};

Gap gapOf(const ProblemState& s, int t, const Prop& prop, const Bone& bone, double u,
          const std::array<double, 3>& fraction) {
  Gap gap;
  gap.g = (1 - u) * s.at(t, bone.a) + u * s.at(t, bone.b);
  gap.coefs[gap.count++] = {t, bone.a, 1 - u};
  gap.coefs[gap.count++] = {t, bone.b, u};
  const std::array<double, 8> w = cornerWeights(fraction);
  for (int k = 0; k < 8; k++) {
    if (w[k] < 1e-12) continue;
    gap.g -= w[k] * s.at(t, prop.points[k]);
    gap.coefs[gap.count++] = {t, prop.points[k], -w[k]};
  }
  return gap;
}

// the separating direction n = +-(c - q) / |c - q| (+ when c is outside the shape point's face) and
// the signed distance d along it (c - q = d n), or 0 when c sits on q (no direction to push along)
bool separation(const Gap& gap, const Eigen::Vector3d& faceNormal, Eigen::Vector3d* n, double* d) {
  const double len = gap.g.norm();
  if (len < 1e-9) return false;
  const double sign = gap.g.dot(faceNormal) >= 0 ? 1.0 : -1.0;
  *n = sign * gap.g / len;
  *d = sign * len;
  return true;
}
}  // namespace

void PropCollisionTerm::localStep(const ProblemState& s, LocalStep& step) {
  if (!on_ || step.iteration == 0 || s.ctx.scene->props.empty()) return;
  const SceneInput& sc = *s.ctx.scene;
  const Targets& tg = *s.ctx.targets;
  const int B = int(sc.bones.size()), P = int(sc.props.size());
  active_.resize(s.blocks());
  for (int b = 0; b < s.blocks(); b++) {
    const int t = s.blockNode[b];
    const int f = s.frameOf(t);
    std::vector<Active>& active = active_[b];
    for (int pi = 0; pi < P; pi++) {
      const Prop& prop = sc.props[pi];
      const PropShape shape = shapeOf(prop, [&](int v) { return s.at(t, v); });
      const PropShape ref = shapeOf(prop, [&](int v) { return Eigen::Vector3d(s.reference(f, v)); });
      Eigen::Array3d lo = s.at(t, prop.points[0]).array(), hi = lo;
      for (int k = 1; k < 8; k++) {
        lo = lo.min(s.at(t, prop.points[k]).array());
        hi = hi.max(s.at(t, prop.points[k]).array());
      }
      for (int bi = 0; bi < B; bi++) {
        const Bone& bone = sc.bones[bi];
        int slots = 0;
        for (const Active& q : active) slots += q.prop == pi && q.bone == bi;
        const double r = step.morphed(tg.radiusScale[bi]) * bone.radius;
        const Eigen::Vector3d a = s.at(t, bone.a), c = s.at(t, bone.b);
        if (slots == 0) {
          const Eigen::Array3d clo = a.cwiseMin(c).array() - r, chi = a.cwiseMax(c).array() + r;
          if ((chi < lo).any() || (hi < clo).any()) continue;  // broad phase: the boxes apart
        }
        const Eigen::Vector3d ra(s.reference(f, bone.a)), rc(s.reference(f, bone.b));
        const double inputDepth = std::max(0.0, bone.radius - nearestSegmentShapePoint(ref, ra, rc).box.distance);
        const double allowed = r - inputDepth;
        // a new point of contact joins where the capsule is deepest now, unless one is held near it
        const SegmentBoxPoint near = nearestSegmentShapePoint(shape, a, c);
        const std::array<double, 8> wNear = cornerWeights(near.box.fraction);
        const bool held = std::any_of(active.begin(), active.end(), [&](const Active& q) {
          if (q.prop != pi || q.bone != bi || std::abs(q.u - near.u) >= kSlotSpacing) return false;
          const std::array<double, 8> wq = cornerWeights(q.fraction);
          Eigen::Vector3d apart(0, 0, 0);
          for (int k = 0; k < 8; k++) apart += (wq[k] - wNear[k]) * s.at(t, prop.points[k]);
          return apart.norm() < kSlotReach;
        });
        if (near.box.distance < allowed && !held && slots < kMaxSlots)
          active.push_back({pi, bi, slots, near.u, near.box.fraction, near.box.face, allowed});
        for (Active& q : active) {
          if (q.prop != pi || q.bone != bi) continue;
          q.allowed = allowed;
          const Gap gap = gapOf(s, t, prop, bone, q.u, q.fraction);
          Eigen::Vector3d n;
          double d;
          if (!separation(gap, shapeNormal(shape, q.face), &n, &d)) continue;
          if (d < allowed) step.activeCollisions++;
          const Eigen::Vector3d target = std::max(d, allowed) * n;
          step.eq.add(s, gap.coefs, gap.count, w_, target.data());
          // keys apart from the capsule pairs' (>= 0, < 2^50) and the balance's (< 0)
          const int64_t key = (int64_t(1) << 50) + ((int64_t(b) * P + pi) * B + bi) * kMaxSlots + q.slot;
          step.extra->push_back({std::vector<Coef>(gap.coefs, gap.coefs + gap.count), w_, 7, key});
          step.linearise([&] {
            Directional dir{};
            std::copy_n(gap.coefs, gap.count, dir.coefs);
            dir.count = gap.count;
            dir.w = w_;
            dir.n = n;
            return dir;
          });
        }
      }
    }
  }
}

double PropCollisionTerm::energy(const ProblemState& s) const {
  double e = 0;
  const SceneInput& sc = *s.ctx.scene;
  for (size_t b = 0; b < active_.size(); b++) {
    const int t = s.blockNode[b];
    for (const Active& q : active_[b]) {
      const Prop& prop = sc.props[q.prop];
      const PropShape shape = shapeOf(prop, [&](int v) { return s.at(t, v); });
      Eigen::Vector3d n;
      double d;
      const Gap gap = gapOf(s, t, prop, sc.bones[q.bone], q.u, q.fraction);
      if (!separation(gap, shapeNormal(shape, q.face), &n, &d)) continue;
      if (d < q.allowed) e += w_ * (q.allowed - d) * (q.allowed - d);
    }
  }
  return e;
}

}  // namespace duet

// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/frame_targets.h"

#include <algorithm>
#include <cmath>

namespace duet {
namespace {

constexpr double kApproachSeconds = 0.15;  // frames around a plant that ease the foot in and out
constexpr int kBlockFrames = 64;           // frames made together (one lock, one pass over the phases)

}  // namespace

FrameTargets::FrameTargets(const SceneInput& s, const Preprocessed& pre, const Settings& st, Targets& t)
    : s_(s), pre_(pre), st_(st), t_(t) {
  const int F = s.frames;
  blockDone_.assign((F + kBlockFrames - 1) / kBlockFrames, 0);
  naiveDone_.assign(F, 0);
  legFactor_ = legFactors(s);
  approachFrames_ = std::max(1, int(std::lround(s.fps * kApproachSeconds)));
  // a foot's phases (heel and ball) in groups that overlap or touch, as makeTargets always had them
  for (const CharacterInfo& ch : s.characters)
    for (const Foot& foot : ch.feet) {
      FootInfo info{&foot, -1, -1};
      for (size_t i = 0; i < s.bones.size(); i++)
        if (s.bones[i].a == foot.ankle && s.bones[i].b == foot.toe) {
          info.k = t.boneScale[i];
          info.length = t.boneLength[i];
        }
      std::vector<Phase> phases;
      for (int v : {foot.ankle, foot.toe})
        if (v >= 0)
          for (auto [a, b] : pre.plants[v]) phases.push_back({a, b, v});
      std::sort(phases.begin(), phases.end(), [](const Phase& x, const Phase& y) { return x.a < y.a; });
      const int base = int(phases_.size());
      phases_.insert(phases_.end(), phases.begin(), phases.end());
      for (size_t g0 = 0; g0 < phases.size();) {
        size_t g1 = g0 + 1;
        int end = phases[g0].b;
        while (g1 < phases.size() && phases[g1].a <= end + 1) end = std::max(end, phases[g1++].b);
        int first = phases[g0].a;
        for (size_t i = g0; i < g1; i++) first = std::min(first, phases[i].a);
        groups_.push_back({int(feet_.size()), first, end, base + int(g0), base + int(g1)});
        g0 = g1;
      }
      feet_.push_back(info);
    }
  groupDone_.assign(groups_.size(), 0);
}

void FrameTargets::ensure(int first, int last) {
  first = std::max(0, first);
  last = std::min(s_.frames - 1, last);
  if (first > last) return;
  std::lock_guard<std::mutex> lock(mutex_);
  for (int b = first / kBlockFrames; b <= last / kBlockFrames; b++)
    if (!blockDone_[b]) {
      makeBlock(b);
      blockDone_[b] = 1;
    }
}

void FrameTargets::makeNaive(int first, int last) {
  const size_t frameSize = size_t(s_.vertices) * 3;
  for (int f = first; f <= last; f++)
    if (!naiveDone_[f]) {
      naiveFrame(s_, st_, legFactor_, f, t_.naive.data() + size_t(f) * frameSize, done_);
      // plant targets are 0 where nothing plants (the arrays come uninitialised); a group or a
      // fixed prop writes its own after this
      std::fill_n(t_.plantTarget.data() + size_t(f) * frameSize, frameSize, 0.0);
      naiveDone_[f] = 1;
    }
}

// Plant targets of one group, k the foot bone's scale:
//   following (default): target_v(f) = o + k ref_v(f), o the group's mean of naive - k ref
//     over its planted frames: a still reference foot gives a still target where the scaled
//     body stands, heel and ball stay the foot's scaled length apart, nothing jumps inside a
//     group, and with every scale 1 the target is the reference itself (no harm done);
//   cleanFootSkate: each vertex held at its mean naive position over the group (the input's
//     own slide goes), the heel put at the foot's scaled length from the ball.
void FrameTargets::makeGroup(const Group& g) {
  makeNaive(g.first, g.last);
  const int V = s_.vertices;
  const Foot& foot = *feet_[g.foot].foot;
  const double k = feet_[g.foot].k, length = feet_[g.foot].length;
  auto ref = [&](int f, int v) { return &s_.positions[(size_t(f) * V + v) * 3]; };
  auto naive = [&](int f, int v) { return &t_.naive[(size_t(f) * V + v) * 3]; };
  auto target = [&](int f, int v) { return &t_.plantTarget[(size_t(f) * V + v) * 3]; };
  double o[3] = {0, 0, 0}, frozen[2][3] = {{0, 0, 0}, {0, 0, 0}}, count[2] = {0, 0};
  int n = 0;
  for (int i = g.phase0; i < g.phase1; i++) {
    const Phase& ph = phases_[i];
    const double kv = k > 0 ? k : t_.vertexScale[ph.v];
    const int side = ph.v == foot.toe;
    for (int f = ph.a; f <= ph.b; f++, n++) {
      t_.planted[size_t(f) * V + ph.v] = 1;
      for (int c = 0; c < 3; c++) {
        o[c] += naive(f, ph.v)[c] - kv * ref(f, ph.v)[c];
        frozen[side][c] += naive(f, ph.v)[c];
      }
      count[side]++;
    }
  }
  for (int c = 0; c < 3; c++) {
    o[c] /= n;
    for (int side = 0; side < 2; side++) frozen[side][c] /= std::max(1.0, count[side]);
  }
  if (st_.cleanFootSkate && count[0] > 0 && count[1] > 0 && length > 0) {
    double d[3], dn = 0;
    for (int c = 0; c < 3; c++) {
      d[c] = frozen[0][c] - frozen[1][c];
      dn += d[c] * d[c];
    }
    dn = std::sqrt(dn);
    if (dn > 1e-9)
      for (int c = 0; c < 3; c++) frozen[0][c] = frozen[1][c] + d[c] * (length / dn);
  }
  for (int i = g.phase0; i < g.phase1; i++) {
    const Phase& ph = phases_[i];
    const double kv = k > 0 ? k : t_.vertexScale[ph.v];
    for (int f = ph.a; f <= ph.b; f++)
      for (int c = 0; c < 3; c++)
        target(f, ph.v)[c] = st_.cleanFootSkate ? frozen[ph.v == foot.toe][c] : o[c] + kv * ref(f, ph.v)[c];
  }
}

void FrameTargets::makeBlock(int block) {
  const int V = s_.vertices, F = s_.frames, K = approachFrames_;
  const int f0 = block * kBlockFrames, f1 = std::min(F - 1, f0 + kBlockFrames - 1);
  makeNaive(f0, f1);
  // every group with a frame here or an edge an approach here starts from, made whole
  for (size_t g = 0; g < groups_.size(); g++)
    if (!groupDone_[g] && groups_[g].first <= f1 + K && groups_[g].last >= f0 - K) {
      makeGroup(groups_[g]);
      groupDone_[g] = 1;
    }
  // a fixed prop is environment: its points are hard-held where the reference has them
  for (const Prop& prop : s_.props) {
    if (!prop.fixed) continue;
    for (int f = f0; f <= f1; f++)
      for (int v : prop.points) {
        t_.planted[size_t(f) * V + v] = 1;
        std::copy_n(&s_.positions[(size_t(f) * V + v) * 3], 3, &t_.plantTarget[(size_t(f) * V + v) * 3]);
      }
  }
  // approaches into and out of each plant phase, per frame in makeTargets' order (vertex, phase, side)
  for (int v = 0; v < V; v++) {
    for (auto [a, b] : pre_.plants[v]) {
      if (a - K > f1 || b + K < f0) continue;
      for (int side = 0; side < 2; side++) {
        const int edge = side == 0 ? a : b;
        makeNaive(edge, edge);  // a vertex with plants but in no foot's group
        const double* target = &t_.plantTarget[(size_t(edge) * V + v) * 3];
        const double* naiveEdge = &t_.naive[(size_t(edge) * V + v) * 3];
        for (int k = 1; k <= K; k++) {
          const int f = side == 0 ? a - k : b + k;
          if (f < f0 || f > f1 || t_.planted[size_t(f) * V + v]) continue;
          const double alpha = 1.0 - double(k) / double(K + 1);
          Targets::Approach ap{v, {0, 0, 0}, alpha};
          for (int c = 0; c < 3; c++)
            ap.target[c] = t_.naive[(size_t(f) * V + v) * 3 + c] + (target[c] - naiveEdge[c]);
          t_.approach[f].push_back(ap);
        }
      }
    }
  }
}

}  // namespace duet

// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/targets.h"

#include <cmath>
#include <stdexcept>

namespace duet {

constexpr double kApproachSeconds = 0.15;  // frames around a plant that ease the foot in and out

double boneScaleOf(const Bone& b, const Settings& st) {
  double s = b.character < int(st.scale.size()) ? st.scale[b.character] : 1.0;
  if (b.character < int(st.segmentScale.size())) s *= st.segmentScale[b.character][b.segment];
  return s;
}

std::vector<double> naiveRetarget(const SceneInput& s, const Settings& st) {
  const int V = s.vertices;
  std::vector<double> out(s.positions.size());
  std::vector<char> done(V);
  for (int f = 0; f < s.frames; f++) {
    const double* ref = s.positions.data() + size_t(f) * V * 3;
    double* p = out.data() + size_t(f) * V * 3;
    std::fill(done.begin(), done.end(), 0);
    for (size_t c = 0; c < s.characters.size(); c++) {
      const int r = s.characters[c].root;
      double sc = c < st.scale.size() ? st.scale[c] : 1.0;
      const double legs = c < st.segmentScale.size() ? st.segmentScale[c][kLegs] : 1.0;
      p[3 * r] = ref[3 * r];
      p[3 * r + 1] = s.floorY + sc * legs * (ref[3 * r + 1] - s.floorY);
      p[3 * r + 2] = ref[3 * r + 2];
      done[r] = 1;
    }
    for (const Bone& b : s.bones) {
      const double k = boneScaleOf(b, st);
      if (!done[b.a]) throw std::invalid_argument("bones must list parents before children");
      for (int c = 0; c < 3; c++) p[3 * b.b + c] = p[3 * b.a + c] + k * (ref[3 * b.b + c] - ref[3 * b.a + c]);
      done[b.b] = 1;
    }
    for (int v = 0; v < V; v++) {
      if (done[v]) continue;  // a vertex no bone reaches: scale about its character's root
      const int c = s.vertexCharacter[v];
      const int r = s.characters[c].root;
      const double sc = c < int(st.scale.size()) ? st.scale[c] : 1.0;
      for (int k = 0; k < 3; k++) p[3 * v + k] = p[3 * r + k] + sc * (ref[3 * v + k] - ref[3 * r + k]);
    }
  }
  return out;
}

Targets makeTargets(const SceneInput& s, const Preprocessed& pre, const Settings& st) {
  const int C = int(s.characters.size());
  if (!st.scale.empty() && int(st.scale.size()) != C) throw std::invalid_argument("give one scale per character");
  for (double k : st.scale) if (!(k > 0.1 && k < 10)) throw std::invalid_argument("a character scale must lie between 0.1 and 10");
  for (const auto& seg : st.segmentScale)
    for (double k : seg) if (!(k > 0.1 && k < 10)) throw std::invalid_argument("a segment scale must lie between 0.1 and 10");
  for (const PositionEdit& e : st.edits)
    if (e.vertex < 0 || e.vertex >= s.vertices || e.frame < 0 || e.frame >= s.frames) throw std::invalid_argument("a posture edit names a vertex or frame out of range");
  Targets t;
  const int V = s.vertices, F = s.frames;
  std::vector<double> sum(pre.meshVertices, 0.0), count(pre.meshVertices, 0.0);
  for (size_t i = 0; i < s.bones.size(); i++) {
    const double k = boneScaleOf(s.bones[i], st);
    t.boneScale.push_back(k);
    t.boneLength.push_back(k * pre.boneLength[i]);
    t.boneRadius.push_back(k * s.bones[i].radius);
    for (int v : {s.bones[i].a, s.bones[i].b}) { sum[v] += k; count[v] += 1; }
  }
  t.vertexScale.assign(pre.meshVertices, 1.0);
  for (int v = 0; v < V; v++) {
    if (count[v] > 0) t.vertexScale[v] = sum[v] / count[v];
    else {
      const int c = s.vertexCharacter[v];
      t.vertexScale[v] = c < int(st.scale.size()) ? st.scale[c] : 1.0;
    }
  }
  t.naive = naiveRetarget(s, st);
  // Plant targets. A planted vertex follows its reference path transformed by the retarget:
  //   target(f) = mean naive + k (ref(f) - mean ref)      over the phase, k the foot's scale,
  // so a still reference foot gives a still target where the scaled body stands, and with every
  // scale 1 the target is the reference itself (the retarget does no harm). cleanFootSkate
  // freezes it at the mean naive position instead: the input's own slide inside the phase goes.
  t.planted.assign(size_t(F) * V, 0);
  t.plantTarget.assign(size_t(F) * V * 3, 0.0);
  const double follow = st.cleanFootSkate ? 0.0 : 1.0;
  std::vector<double> footScale(V, 0.0);  // the foot bone's scale at its ankle and toe
  for (const CharacterInfo& ch : s.characters)
    for (const Foot& foot : ch.feet)
      for (size_t i = 0; i < s.bones.size(); i++)
        if (s.bones[i].a == foot.ankle && s.bones[i].b == foot.toe) footScale[foot.ankle] = footScale[foot.toe] = t.boneScale[i];
  auto ref = [&](int f, int v) { return &s.positions[(size_t(f) * V + v) * 3]; };
  for (int v = 0; v < V; v++) {
    const double k = footScale[v] > 0 ? footScale[v] : t.vertexScale[v];
    for (auto [a, b] : pre.plants[v]) {
      double m[3] = {0, 0, 0}, r[3] = {0, 0, 0};
      for (int f = a; f <= b; f++)
        for (int c = 0; c < 3; c++) { m[c] += t.naive[(size_t(f) * V + v) * 3 + c]; r[c] += ref(f, v)[c]; }
      for (int c = 0; c < 3; c++) { m[c] /= (b - a + 1); r[c] /= (b - a + 1); }
      for (int f = a; f <= b; f++) {
        t.planted[size_t(f) * V + v] = 1;
        for (int c = 0; c < 3; c++) t.plantTarget[(size_t(f) * V + v) * 3 + c] = m[c] + follow * k * (ref(f, v)[c] - r[c]);
      }
    }
  }
  // A foot planted at heel and ball at once must keep its own length between the two targets:
  // an ankle phase that overlaps a toe phase is anchored to the toe target at the first frame f0
  // they share, at the foot's scaled length (following: k (ref_ankle(f0) - ref_toe(f0)), then
  // the ankle's own scaled reference path; frozen: along the direction of the two means).
  for (const CharacterInfo& ch : s.characters) {
    for (const Foot& foot : ch.feet) {
      if (foot.ankle < 0 || foot.toe < 0 || footScale[foot.ankle] <= 0) continue;
      const double k = footScale[foot.ankle];
      double length = -1;
      for (size_t i = 0; i < s.bones.size(); i++)
        if (s.bones[i].a == foot.ankle && s.bones[i].b == foot.toe) length = t.boneLength[i];
      for (auto [a, b] : pre.plants[foot.ankle]) {
        int f0 = a;
        while (f0 <= b && !t.planted[size_t(f0) * V + foot.toe]) f0++;
        if (f0 > b) continue;
        const double* toe = &t.plantTarget[(size_t(f0) * V + foot.toe) * 3];
        const double* ankle = &t.plantTarget[(size_t(f0) * V + foot.ankle) * 3];
        double shift[3];
        if (st.cleanFootSkate) {
          const double d[3] = {ankle[0] - toe[0], ankle[1] - toe[1], ankle[2] - toe[2]};
          const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
          if (n < 1e-9) continue;
          for (int c = 0; c < 3; c++) shift[c] = toe[c] + d[c] * (length / n) - ankle[c];
        } else {
          for (int c = 0; c < 3; c++) shift[c] = toe[c] + k * (ref(f0, foot.ankle)[c] - ref(f0, foot.toe)[c]) - ankle[c];
        }
        for (int g = a; g <= b; g++)
          for (int c = 0; c < 3; c++) t.plantTarget[(size_t(g) * V + foot.ankle) * 3 + c] += shift[c];
      }
    }
  }
  // approaches into and out of each plant phase
  t.approach.assign(F, {});
  const int K = std::max(1, int(std::lround(s.fps * kApproachSeconds)));
  for (int v = 0; v < V; v++) {
    for (auto [a, b] : pre.plants[v]) {
      for (int side = 0; side < 2; side++) {
        const int edge = side == 0 ? a : b;
        const double* target = &t.plantTarget[(size_t(edge) * V + v) * 3];
        const double* naiveEdge = &t.naive[(size_t(edge) * V + v) * 3];
        for (int k = 1; k <= K; k++) {
          const int f = side == 0 ? a - k : b + k;
          if (f < 0 || f >= F || t.planted[size_t(f) * V + v]) continue;
          const double alpha = 1.0 - double(k) / double(K + 1);
          Targets::Approach ap{v, {0, 0, 0}, alpha};
          for (int c = 0; c < 3; c++) ap.target[c] = t.naive[(size_t(f) * V + v) * 3 + c] + (target[c] - naiveEdge[c]);
          t.approach[f].push_back(ap);
        }
      }
    }
  }
  return t;
}

}  // namespace duet

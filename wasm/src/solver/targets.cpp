// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/targets.h"

#include <algorithm>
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
  std::vector<double> legFactor(s.characters.size(), 0.0), legCount(s.characters.size(), 0.0);
  for (const Bone& b : s.bones)
    if (b.segment == kLegs) {
      legFactor[b.character] += b.lengthScale;
      legCount[b.character] += 1;
    }
  for (size_t c = 0; c < legFactor.size(); c++) legFactor[c] = legCount[c] > 0 ? legFactor[c] / legCount[c] : 1.0;
  for (int f = 0; f < s.frames; f++) {
    const double* ref = s.positions.data() + size_t(f) * V * 3;
    double* p = out.data() + size_t(f) * V * 3;
    std::fill(done.begin(), done.end(), 0);
    for (size_t c = 0; c < s.characters.size(); c++) {
      const int r = s.characters[c].root;
      double sc = c < st.scale.size() ? st.scale[c] : 1.0;
      const double legs = c < st.segmentScale.size() ? st.segmentScale[c][kLegs] : 1.0;
      p[3 * r] = ref[3 * r];
      // the hips stand as high as the legs have grown
      p[3 * r + 1] = s.floorY + sc * legs * legFactor[c] * (ref[3 * r + 1] - s.floorY);
      p[3 * r + 2] = ref[3 * r + 2];
      done[r] = 1;
    }
    for (const Bone& b : s.bones) {
      const double k = boneScaleOf(b, st) * b.lengthScale;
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

void validateSettings(const SceneInput& s, const Settings& st) {
  const int C = int(s.characters.size());
  if (!st.scale.empty() && int(st.scale.size()) != C) throw std::invalid_argument("give one scale per character");
  for (double k : st.scale)
    if (!(k > 0.1 && k < 10)) throw std::invalid_argument("a character scale must lie between 0.1 and 10");
  for (const auto& seg : st.segmentScale)
    for (double k : seg)
      if (!(k > 0.1 && k < 10)) throw std::invalid_argument("a segment scale must lie between 0.1 and 10");
  for (const PositionEdit& e : st.edits)
    if (e.vertex < 0 || e.vertex >= s.vertices || e.frame < 0 || e.frame >= s.frames)
      throw std::invalid_argument("a posture edit names a vertex or frame out of range");
  for (const PinContact& p : st.pins)
    if (p.a < 0 || p.a >= s.vertices || p.b < 0 || p.b >= s.vertices || p.a == p.b || p.from < 0 || p.to < p.from ||
        p.to >= s.frames)
      throw std::invalid_argument("a pin names a vertex or frame range out of range (or one vertex twice)");
}

Targets makeTargets(const SceneInput& s, const Preprocessed& pre, const Settings& st) {
  validateSettings(s, st);
  Targets t;
  const int V = s.vertices, F = s.frames;
  std::vector<double> sum(pre.meshVertices, 0.0), count(pre.meshVertices, 0.0), userSum(pre.meshVertices, 0.0);
  for (size_t i = 0; i < s.bones.size(); i++) {
    const double user = boneScaleOf(s.bones[i], st), k = user * s.bones[i].lengthScale;
    t.boneScale.push_back(k);
    t.radiusScale.push_back(user);
    t.boneLength.push_back(k * pre.boneLength[i]);
    t.boneRadius.push_back(user * s.bones[i].radius);
    for (int v : {s.bones[i].a, s.bones[i].b}) {
      sum[v] += k;
      userSum[v] += user;
      count[v] += 1;
    }
  }
  t.vertexScale.assign(pre.meshVertices, 1.0);
  t.contactScale.assign(pre.meshVertices, 1.0);
  for (int v = 0; v < V; v++) {
    if (count[v] > 0) {
      t.vertexScale[v] = sum[v] / count[v];
      t.contactScale[v] = userSum[v] / count[v];
    } else {
      const int c = s.vertexCharacter[v];
      t.vertexScale[v] = t.contactScale[v] = c < int(st.scale.size()) ? st.scale[c] : 1.0;
    }
  }
  t.naive = naiveRetarget(s, st);
  // Plant targets, per group of a foot's phases that overlap or touch (heel and ball together,
  // and the pieces of one long plant), k the foot bone's scale:
  //   following (default): target_v(f) = o + k ref_v(f), o the group's mean of naive - k ref
  //     over its planted frames: a still reference foot gives a still target where the scaled
  //     body stands, heel and ball stay the foot's scaled length apart, nothing jumps inside a
  //     group, and with every scale 1 the target is the reference itself (no harm done);
  //   cleanFootSkate: each vertex held at its mean naive position over the group (the input's
  //     own slide goes), the heel put at the foot's scaled length from the ball.
  t.planted.assign(size_t(F) * V, 0);
  t.plantTarget.assign(size_t(F) * V * 3, 0.0);
  auto ref = [&](int f, int v) { return &s.positions[(size_t(f) * V + v) * 3]; };
  auto naive = [&](int f, int v) { return &t.naive[(size_t(f) * V + v) * 3]; };
  auto target = [&](int f, int v) { return &t.plantTarget[(size_t(f) * V + v) * 3]; };
  for (const CharacterInfo& ch : s.characters) {
    for (const Foot& foot : ch.feet) {
      double k = -1, length = -1;
      for (size_t i = 0; i < s.bones.size(); i++)
        if (s.bones[i].a == foot.ankle && s.bones[i].b == foot.toe) {
          k = t.boneScale[i];
          length = t.boneLength[i];
        }
      struct Phase {
        int a, b, v;
      };
      std::vector<Phase> phases;
      for (int v : {foot.ankle, foot.toe})
        if (v >= 0)
          for (auto [a, b] : pre.plants[v]) phases.push_back({a, b, v});
      std::sort(phases.begin(), phases.end(), [](const Phase& x, const Phase& y) { return x.a < y.a; });
      for (size_t g0 = 0; g0 < phases.size();) {
        size_t g1 = g0 + 1;
        int end = phases[g0].b;
        while (g1 < phases.size() && phases[g1].a <= end + 1) end = std::max(end, phases[g1++].b);
        double o[3] = {0, 0, 0}, frozen[2][3] = {{0, 0, 0}, {0, 0, 0}}, count[2] = {0, 0};
        int n = 0;
        for (size_t i = g0; i < g1; i++) {
          const Phase& ph = phases[i];
          const double kv = k > 0 ? k : t.vertexScale[ph.v];
          const int side = ph.v == foot.toe;
          for (int f = ph.a; f <= ph.b; f++, n++) {
            t.planted[size_t(f) * V + ph.v] = 1;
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
        if (st.cleanFootSkate && count[0] > 0 && count[1] > 0 && length > 0) {
          double d[3], dn = 0;
          for (int c = 0; c < 3; c++) {
            d[c] = frozen[0][c] - frozen[1][c];
            dn += d[c] * d[c];
          }
          dn = std::sqrt(dn);
          if (dn > 1e-9)
            for (int c = 0; c < 3; c++) frozen[0][c] = frozen[1][c] + d[c] * (length / dn);
        }
        for (size_t i = g0; i < g1; i++) {
          const Phase& ph = phases[i];
          const double kv = k > 0 ? k : t.vertexScale[ph.v];
          for (int f = ph.a; f <= ph.b; f++)
            for (int c = 0; c < 3; c++)
              target(f, ph.v)[c] = st.cleanFootSkate ? frozen[ph.v == foot.toe][c] : o[c] + kv * ref(f, ph.v)[c];
        }
        g0 = g1;
      }
    }
  }
  // a fixed prop is environment: its points are hard-held where the reference has them
  for (const Prop& prop : s.props) {
    if (!prop.fixed) continue;
    for (int f = 0; f < F; f++)
      for (int v : prop.points) {
        t.planted[size_t(f) * V + v] = 1;
        std::copy_n(ref(f, v), 3, target(f, v));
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

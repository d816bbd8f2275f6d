// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/targets.h"

#include "solver/frame_targets.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace duet {

double boneScaleOf(const Bone& b, const Settings& st) {
  double s = b.character < int(st.scale.size()) ? st.scale[b.character] : 1.0;
  if (b.character < int(st.segmentScale.size())) s *= st.segmentScale[b.character][b.segment];
  return s;
}

std::vector<double> legFactors(const SceneInput& s) {
  std::vector<double> legFactor(s.characters.size(), 0.0), legCount(s.characters.size(), 0.0);
  for (const Bone& b : s.bones)
    if (b.segment == kLegs) {
      legFactor[b.character] += b.lengthScale;
      legCount[b.character] += 1;
    }
  for (size_t c = 0; c < legFactor.size(); c++) legFactor[c] = legCount[c] > 0 ? legFactor[c] / legCount[c] : 1.0;
  return legFactor;
}

void naiveFrame(const SceneInput& s, const Settings& st, const std::vector<double>& legFactor, int f, double* p,
                std::vector<char>& done) {
  const int V = s.vertices;
  const double* ref = s.positions.data() + size_t(f) * V * 3;
  done.assign(V, 0);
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

std::vector<double> naiveRetarget(const SceneInput& s, const Settings& st) {
  std::vector<double> out(s.positions.size());
  std::vector<char> done;
  const std::vector<double> legFactor = legFactors(s);
  for (int f = 0; f < s.frames; f++) naiveFrame(s, st, legFactor, f, out.data() + size_t(f) * s.vertices * 3, done);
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

Targets boneTargets(const SceneInput& s, const Preprocessed& pre, const Settings& st) {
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
  t.naive.resize(size_t(F) * V * 3);  // uninitialised: FrameTargets makes each frame before it is read
  t.planted.assign(size_t(F) * V, 0);
  t.plantTarget.resize(size_t(F) * V * 3);
  t.approach.assign(F, {});
  return t;
}

Targets makeTargets(const SceneInput& s, const Preprocessed& pre, const Settings& st) {
  Targets t = boneTargets(s, pre, st);
  FrameTargets(s, pre, st, t).ensure(0, s.frames - 1);
  return t;
}

}  // namespace duet

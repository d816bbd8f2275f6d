// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/metrics.h"

#include <algorithm>
#include <cmath>

#include "solver/capsules.h"

namespace duet {
namespace {
inline Eigen::Vector3d at(const double* p, int V, int f, int v) {
  const double* q = p + (size_t(f) * V + v) * 3;
  return {q[0], q[1], q[2]};
}

// deepest inter-character capsule overlap in frame f (metres, <= 0 means none): only pairs whose
// boxes overlap can overlap
double deepestOverlap(const SceneInput& s, CapsulePairBoxes& op, const double* p, int f,
                      const std::vector<double>& radius) {
  double worst = 0;
  for (int k : op.overlapping(s.bones, p + size_t(f) * s.vertices * 3, radius)) {
    const auto [i, j] = op.pairs()[k];
    const Bone &P = s.bones[i], &Q = s.bones[j];
    const Eigen::Vector3d a = at(p, s.vertices, f, P.a), b = at(p, s.vertices, f, P.b);
    const Eigen::Vector3d c = at(p, s.vertices, f, Q.a), d = at(p, s.vertices, f, Q.b);
    worst = std::max(worst, radius[i] + radius[j] - closestSegmentPoints(a, b, c, d).distance);
  }
  return worst;
}

// eq. 5 per frame, per character and frame, and their means
void measureBoneError(const SceneInput& s, const Targets& tg, const double* p, Metrics& m) {
  const int F = s.frames, V = s.vertices, C = int(s.characters.size());
  double total = 0;
  m.boneErrorPctPerFrame.assign(F, 0.0);
  m.boneErrorPctPerCharacterFrame.assign(C, std::vector<double>(F, 0.0));
  std::vector<int> bonesOf(C, 0);
  for (const Bone& b : s.bones) bonesOf[b.character]++;
  for (int f = 0; f < F; f++) {
    double frameErr = 0;
    for (size_t i = 0; i < s.bones.size(); i++) {
      const int c = s.bones[i].character;
      const double e = std::abs((at(p, V, f, s.bones[i].a) - at(p, V, f, s.bones[i].b)).norm() - tg.boneLength[i]) /
                       tg.boneLength[i];
      frameErr += e;
      m.boneErrorPctPerCharacterFrame[c][f] += 100.0 * e / bonesOf[c];
    }
    m.boneErrorPctPerFrame[f] = s.bones.empty() ? 0 : 100.0 * frameErr / s.bones.size();
    total += frameErr;
  }
  m.boneErrorPct = s.bones.empty() ? 0 : 100.0 * total / (double(F) * s.bones.size());
  for (int c = 0; c < C; c++) {  // every frame has each of the character's bones: the mean of its series
    double sum = 0;
    for (double v : m.boneErrorPctPerCharacterFrame[c]) sum += v;
    m.boneErrorPctPerCharacter.push_back(F > 0 ? sum / F : 0);
  }
}

// eq. 6, (m/s)^2
double jointVelocityDiff(const SceneInput& s, const double* p) {
  const int F = s.frames, V = s.vertices;
  const double* ref = s.positions.data();
  const double dt = 1.0 / s.fps;
  double vel = 0;
  for (int f = 1; f < F; f++) {
    double sum = 0;
    for (int v = 0; v < V; v++) {
      const Eigen::Vector3d d =
          (at(p, V, f, v) - at(p, V, f - 1, v)) / dt - (at(ref, V, f, v) - at(ref, V, f - 1, v)) / dt;
      sum += d.squaredNorm();
    }
    vel += sum / V;
  }
  return F > 1 ? vel / F : 0;
}

// sum over the frames' reference contacts of | |p_a - p_b| - r | (m), in their order
double contactErrorSum(const SceneInput& s, const ReferenceMeasures& ref, const double* p) {
  double sum = 0;
  for (int f = 0; f < s.frames; f++)
    for (size_t i = ref.contactStart[f]; i < ref.contactStart[f + 1]; i++) {
      const ReferenceContact& k = ref.contacts[i];
      sum += std::abs((at(p, s.vertices, f, k.a) - at(p, s.vertices, f, k.b)).norm() - k.r);
    }
  return sum;
}

void measureFootSlide(const SceneInput& s, const Preprocessed& pre, const double* p, Metrics& m) {
  const int V = s.vertices;
  double slide = 0;
  int phases = 0;
  for (int v = 0; v < V; v++) {
    for (auto [a, b] : pre.plants[v]) {
      double worst = 0;
      const Eigen::Vector3d p0 = at(p, V, a, v);
      for (int f = a; f <= b; f++) {
        const Eigen::Vector3d q = at(p, V, f, v);
        worst = std::max(worst, std::hypot(q.x() - p0.x(), q.z() - p0.z()));
      }
      slide += worst;
      phases++;
      m.footSlideMaxMm = std::max(m.footSlideMaxMm, 1000.0 * worst);
    }
  }
  m.footSlideMm = phases ? 1000.0 * slide / phases : 0;
}

// frame f's scene vertices followed by the ground points: the Laplacian mesh's vertices (m)
void frameMesh(const SceneInput& s, const Preprocessed& pre, const double* p, int f, std::vector<double>& mesh) {
  std::copy_n(p + size_t(f) * s.vertices * 3, s.vertices * 3, mesh.begin());
  std::copy_n(pre.groundAt(f), pre.groundCount * 3, mesh.begin() + s.vertices * 3);
}

// the Laplacian energy of each motion; each frame's operator and scaled targets delta' once
void measureLaplacianEnergy(const SceneInput& s, const Preprocessed& pre, const Targets& tg,
                            const std::vector<const double*>& motions, std::vector<Metrics>& out) {
  const int M = pre.meshVertices, V = s.vertices;
  std::vector<double> mesh(M * 3), refMesh(M * 3), target(M * 3);
  for (int f = 0; f < s.frames; f++) {
    frameMesh(s, pre, s.positions.data(), f, refMesh);
    const LaplacianOperator L = frameLaplacian(s, pre, f);
    for (int r = 0; r < M; r++) {  // x, y, z together: one walk of the row, each coordinate's sum in its order
      double d[3] = {0, 0, 0};
      for (int e = L.start[r]; e < L.start[r + 1]; e++) {
        const int q = L.neighbour[e];
        const double w = L.weight[e] * edgeScale(tg, r, q, V);
        for (int c = 0; c < 3; c++) d[c] += w * (refMesh[3 * r + c] - refMesh[3 * q + c]);
      }
      std::copy_n(d, 3, &target[3 * r]);
    }
    for (size_t k = 0; k < motions.size(); k++) {
      frameMesh(s, pre, motions[k], f, mesh);
      for (int r = 0; r < M; r++) {
        double lx[3] = {mesh[3 * r], mesh[3 * r + 1], mesh[3 * r + 2]};
        for (int e = L.start[r]; e < L.start[r + 1]; e++)
          for (int c = 0; c < 3; c++) lx[c] -= L.weight[e] * mesh[3 * L.neighbour[e] + c];
        for (int c = 0; c < 3; c++)
          out[k].laplacianEnergy += (lx[c] - target[3 * r + c]) * (lx[c] - target[3 * r + c]);
      }
    }
  }
}
}  // namespace

ReferenceMeasures measureReference(const SceneInput& s, const Preprocessed& pre, double threshold) {
  ReferenceMeasures ref;
  ref.contactThreshold = threshold;
  const int V = s.vertices;
  const double* r = s.positions.data();
  ref.contactStart.push_back(0);
  for (int f = 0; f < s.frames; f++) {
    for (int a = 0; a < V; a++)
      for (int b = a + 1; b < V; b++) {
        if (s.vertexCharacter[a] == s.vertexCharacter[b]) continue;
        const double dr = (at(r, V, f, a) - at(r, V, f, b)).norm();
        if (dr < threshold) ref.contacts.push_back({a, b, dr});
      }
    ref.contactStart.push_back(ref.contacts.size());
  }
  CapsulePairBoxes pairs(interCharacterPairs(s.bones, pre.capsulePairs));
  std::vector<double> radius;
  for (const Bone& b : s.bones) radius.push_back(b.radius);
  for (int f = 0; f < s.frames; f++) {
    const double o = deepestOverlap(s, pairs, r, f, radius);
    ref.penetrationMaxMm = std::max(ref.penetrationMaxMm, 1000.0 * o);
    if (o > 0.001) ref.penetrationFrames++;
  }
  return ref;
}

std::vector<Metrics> measureMotions(const SceneInput& s, const Preprocessed& pre, const Targets& tg,
                                    const ReferenceMeasures& ref, const std::vector<const double*>& motions) {
  const size_t K = motions.size();
  std::vector<Metrics> out(K);
  CapsulePairBoxes pairs(interCharacterPairs(s.bones, pre.capsulePairs));
  for (size_t k = 0; k < K; k++) {
    Metrics& m = out[k];
    measureBoneError(s, tg, motions[k], m);
    m.jointVelocityDiff = jointVelocityDiff(s, motions[k]);
    measureFootSlide(s, pre, motions[k], m);
    for (int f = 0; f < s.frames; f++) {
      const double o = deepestOverlap(s, pairs, motions[k], f, tg.boneRadius);
      m.penetrationMaxMm = std::max(m.penetrationMaxMm, 1000.0 * o);
      if (o > 0.001) m.penetrationFrames++;
    }
    const size_t pairsInContact = ref.contacts.size();
    m.contactPairs = int(pairsInContact);
    m.contactErrorMm = pairsInContact ? 1000.0 * contactErrorSum(s, ref, motions[k]) / double(pairsInContact) : 0;
    m.referencePenetrationMaxMm = ref.penetrationMaxMm;
    m.referencePenetrationFrames = ref.penetrationFrames;
  }
  measureLaplacianEnergy(s, pre, tg, motions, out);
  return out;
}

Metrics measure(const SceneInput& s, const Preprocessed& pre, const Targets& tg, const double* p, double threshold) {
  return measureMotions(s, pre, tg, measureReference(s, pre, threshold), {p}).front();
}

}  // namespace duet

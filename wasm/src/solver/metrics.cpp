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

// deepest inter-character capsule overlap in frame f (metres, <= 0 means none)
double deepestOverlap(const SceneInput& s, const Preprocessed& pre, const double* p, int f,
                      const std::vector<double>& radius) {
  double worst = 0;
  for (auto [i, j] : pre.capsulePairs) {
    const Bone &P = s.bones[i], &Q = s.bones[j];
    if (P.character == Q.character) continue;
    const Eigen::Vector3d a = at(p, s.vertices, f, P.a), b = at(p, s.vertices, f, P.b);
    const Eigen::Vector3d c = at(p, s.vertices, f, Q.a), d = at(p, s.vertices, f, Q.b);
    if (!capsuleBoxesOverlap(a, b, radius[i], c, d, radius[j])) continue;
    worst = std::max(worst, radius[i] + radius[j] - closestSegmentPoints(a, b, c, d).distance);
  }
  return worst;
}
}  // namespace

Metrics measure(const SceneInput& s, const Preprocessed& pre, const Targets& tg, const double* p, double threshold) {
  Metrics m;
  const int F = s.frames, V = s.vertices;
  const double* ref = s.positions.data();
  const int C = int(s.characters.size());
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
  m.jointVelocityDiff = F > 1 ? vel / F : 0;

  double contact = 0;
  long pairs = 0;
  for (int f = 0; f < F; f++) {
    for (int a = 0; a < V; a++) {
      for (int b = a + 1; b < V; b++) {
        if (s.vertexCharacter[a] == s.vertexCharacter[b]) continue;
        const double dr = (at(ref, V, f, a) - at(ref, V, f, b)).norm();
        if (dr >= threshold) continue;
        contact += std::abs((at(p, V, f, a) - at(p, V, f, b)).norm() - dr);
        pairs++;
      }
    }
  }
  m.contactPairs = int(pairs);
  m.contactErrorMm = pairs ? 1000.0 * contact / pairs : 0;

  std::vector<double> refRadius;
  for (const Bone& b : s.bones) refRadius.push_back(b.radius);
  for (int f = 0; f < F; f++) {
    const double o = deepestOverlap(s, pre, p, f, tg.boneRadius);
    m.penetrationMaxMm = std::max(m.penetrationMaxMm, 1000.0 * o);
    if (o > 0.001) m.penetrationFrames++;
    const double r = deepestOverlap(s, pre, ref, f, refRadius);
    m.referencePenetrationMaxMm = std::max(m.referencePenetrationMaxMm, 1000.0 * r);
    if (r > 0.001) m.referencePenetrationFrames++;
  }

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

  const int M = pre.meshVertices;
  std::vector<double> mesh(M * 3), refMesh(M * 3);
  for (int f = 0; f < F; f++) {
    std::copy_n(p + size_t(f) * V * 3, V * 3, mesh.begin());
    std::copy(pre.ground.begin(), pre.ground.end(), mesh.begin() + V * 3);
    std::copy_n(ref + size_t(f) * V * 3, V * 3, refMesh.begin());
    std::copy(pre.ground.begin(), pre.ground.end(), refMesh.begin() + V * 3);
    const LaplacianOperator L = frameLaplacian(s, pre, f);
    for (int r = 0; r < M; r++) {
      for (int c = 0; c < 3; c++) {
        double lx = mesh[3 * r + c], d = 0;
        for (int e = L.start[r]; e < L.start[r + 1]; e++) {
          const int q = L.neighbour[e];
          lx -= L.weight[e] * mesh[3 * q + c];
          d += L.weight[e] * edgeScale(tg, r, q, V) * (refMesh[3 * r + c] - refMesh[3 * q + c]);
        }
        m.laplacianEnergy += (lx - d) * (lx - d);
      }
    }
  }
  return m;
}

}  // namespace duet

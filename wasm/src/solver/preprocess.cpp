// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/preprocess.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

#include "mesh/interaction_mesh.h"
#include "solver/capsules.h"
#include "solver/foot_plants.h"

namespace duet {

void validateScene(const SceneInput& s) {
  auto fail = [](const std::string& m) { throw std::invalid_argument(m); };
  if (s.frames < 1) fail("the scene has no frames");
  if (s.vertices < 2) fail("the scene has fewer than two vertices");
  if (s.positions.size() != size_t(s.frames) * s.vertices * 3)
    fail("positions must hold frames * vertices * 3 values");
  if (int(s.vertexCharacter.size()) != s.vertices) fail("vertexCharacter must hold one entry per vertex");
  if (!(s.fps > 0)) fail("fps must be positive");
  for (double v : s.positions)
    if (!std::isfinite(v)) fail("positions contain a non-finite value");
  const int C = int(s.characters.size());
  for (int c : s.vertexCharacter)
    if (c < 0 || c >= C) fail("vertexCharacter names a character that does not exist");
  for (const Bone& b : s.bones) {
    if (b.a < 0 || b.b < 0 || b.a >= s.vertices || b.b >= s.vertices || b.a == b.b)
      fail("a bone names a vertex out of range");
    if (b.character < 0 || b.character >= C) fail("a bone names a character that does not exist");
    if (b.segment < 0 || b.segment >= kSegmentCount) fail("a bone has an unknown segment class");
    if (!(b.lengthScale > 0.1 && b.lengthScale < 10)) fail("a bone's lengthScale must lie between 0.1 and 10");
  }
  for (const CharacterInfo& ch : s.characters) {
    if (ch.root < 0 || ch.root >= s.vertices) fail("a character's root vertex is out of range");
    for (const Foot& f : ch.feet)
      for (int v : {f.ankle, f.toe})
        if (v >= s.vertices) fail("a foot vertex is out of range");
  }
  const int bodies = C - int(s.props.size());
  for (size_t k = 0; k < s.props.size(); k++) {
    const Prop& p = s.props[k];
    if (p.character != bodies + int(k)) fail("props' characters must follow the bodies', in order");
    if (p.scaleWith >= bodies) fail("a prop scales with a character that is not a body");
    if (p.points.size() < 8) fail("a prop needs its 8 box corners");
    for (int v : p.points)
      if (v < 0 || v >= s.vertices || s.vertexCharacter[v] != p.character)
        fail("a prop's point is not one of its character's vertices");
  }
  for (const Bone& b : s.bones)
    if (b.character >= bodies) fail("a prop has no bones (its rigidity is its own term)");
}

void meshPositions(const SceneInput& s, const Preprocessed& pre, int f, double* out) {
  std::copy_n(s.positions.data() + size_t(f) * s.vertices * 3, s.vertices * 3, out);
  std::copy_n(pre.groundAt(f), pre.groundCount * 3, out + s.vertices * 3);
}

constexpr double kFloorLevel = 0.15;  // metres above the floor: the feet

// Per frame the roots' extent on the floor (x and z), then its running minimum and maximum over
// the window (monotonic deques: linear in the take's length).
std::vector<double> groundGrid(const SceneInput& s) {
  const int F = s.frames;
  std::vector<double> lo[2], hi[2];
  for (int a = 0; a < 2; a++) {
    lo[a].assign(F, 1e30);
    hi[a].assign(F, -1e30);
  }
  for (int f = 0; f < F; f++)
    for (const CharacterInfo& ch : s.characters) {
      const double* p = s.positions.data() + (size_t(f) * s.vertices + ch.root) * 3;
      for (int a = 0; a < 2; a++) {
        lo[a][f] = std::min(lo[a][f], p[2 * a]);
        hi[a][f] = std::max(hi[a][f], p[2 * a]);
      }
    }
  const int H = std::max(0, int(std::lround(kGroundWindowSeconds * s.fps)));
  // windowed[f] = extreme of series over [f - H, f + H]; better(x, y): x replaces y
  auto windowed = [&](const std::vector<double>& series, auto better) {
    std::vector<double> out(F);
    std::deque<int> q;  // frame indices, their values from best to worst
    int next = 0;
    for (int f = 0; f < F; f++) {
      for (; next < F && next <= f + H; next++) {
        while (!q.empty() && !better(series[q.back()], series[next])) q.pop_back();
        q.push_back(next);
      }
      while (q.front() < f - H) q.pop_front();
      out[f] = series[q.front()];
    }
    return out;
  };
  auto less = [](double x, double y) { return x < y; };
  auto more = [](double x, double y) { return x > y; };
  const std::vector<double> wlo[2] = {windowed(lo[0], less), windowed(lo[1], less)};
  const std::vector<double> whi[2] = {windowed(hi[0], more), windowed(hi[1], more)};
  std::vector<double> g;
  g.reserve(size_t(F) * kGroundPoints * 3);
  for (int f = 0; f < F; f++)
    for (int i = 0; i < 3; i++)
      for (int k = 0; k < 3; k++) {
        g.push_back(wlo[0][f] - 0.5 + (whi[0][f] - wlo[0][f] + 1.0) * i / 2.0);
        g.push_back(s.floorY);
        g.push_back(wlo[1][f] - 0.5 + (whi[1][f] - wlo[1][f] + 1.0) * k / 2.0);
      }
  return g;
}

LaplacianOperator frameLaplacian(const SceneInput& s, const Preprocessed& pre, int f) {
  std::vector<double> xyz(size_t(pre.meshVertices) * 3);
  meshPositions(s, pre, f, xyz.data());
  return laplacianOperator(xyz.data(), pre.meshVertices, pre.meshes.ends(f), pre.meshes.edgeCount(f));
}

// One frame's interaction mesh, as the uint16 ends of its edges (frame_meshes.h).
static void meshFrame(const SceneInput& s, const Preprocessed& pre, int f, std::vector<double>& xyz,
                      std::vector<uint16_t>& out) {
  meshPositions(s, pre, f, xyz.data());
  const auto edges = interactionMeshEdges(xyz.data(), pre.meshVertices);
  out.resize(2 * edges.size());
  for (size_t e = 0; e < edges.size(); e++) {
    out[2 * e] = uint16_t(edges[e].first);
    out[2 * e + 1] = uint16_t(edges[e].second);
  }
}

// Every frame's mesh (meshFrame). Frames are independent, so `threads` workers (this thread one
// of them) take the next frame from a shared counter and write only that frame's slots: the
// result does not depend on the thread count. Only this thread reports progress (the callback
// may call into JS); the first failure stops the others and is rethrown here.
static void meshFrames(const SceneInput& s, Preprocessed& pre, int threads, const ProgressFn& progress) {
  std::vector<std::vector<uint16_t>> edges(size_t(s.frames));
  std::atomic<int> next{0}, done{0};
  std::exception_ptr failure;
  std::mutex failureMutex;
  auto work = [&](bool reports) {
    std::vector<double> xyz(size_t(pre.meshVertices) * 3);
    int reported = 0;
    try {
      for (int f = next++; f < s.frames; f = next++) {
        meshFrame(s, pre, f, xyz, edges[size_t(f)]);
        const int n = ++done;
        if (reports && progress && (n - reported >= 32 || n == s.frames)) {
          progress({"preprocess", n, s.frames});
          reported = n;
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failureMutex);
      if (!failure) failure = std::current_exception();
      next = s.frames;
    }
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < std::min(threads, s.frames); i++) pool.emplace_back(work, false);
  work(true);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  pre.meshes = FrameMeshes(edges);
  if (progress) progress({"preprocess", s.frames, s.frames});
}

Preprocessed preprocess(const SceneInput& s, bool groundPoints, const ProgressFn& progress, bool relativeBoneWeights,
                        int threads) {
  validateScene(s);
  const auto t0 = std::chrono::steady_clock::now();
  Preprocessed pre;
  pre.frames = s.frames;
  pre.vertices = s.vertices;
  if (groundPoints) pre.ground = groundGrid(s);
  pre.groundCount = groundPoints ? kGroundPoints : 0;
  pre.meshVertices = pre.vertices + pre.groundCount;
  if (pre.meshVertices > FrameMeshes::kMaxVertices)
    throw std::invalid_argument("the scene has more vertices than its interaction mesh can hold (" +
                                std::to_string(FrameMeshes::kMaxVertices) + ")");
  meshFrames(s, pre, threads, progress);
  // reference bone lengths
  for (const Bone& b : s.bones) {
    double sum = 0;
    for (int f = 0; f < s.frames; f++) {
      const double* p = s.positions.data() + size_t(f) * s.vertices * 3;
      sum += std::sqrt((p[3 * b.a] - p[3 * b.b]) * (p[3 * b.a] - p[3 * b.b]) +
                       (p[3 * b.a + 1] - p[3 * b.b + 1]) * (p[3 * b.a + 1] - p[3 * b.b + 1]) +
                       (p[3 * b.a + 2] - p[3 * b.b + 2]) * (p[3 * b.a + 2] - p[3 * b.b + 2]));
    }
    pre.boneLength.push_back(sum / s.frames);
  }
  double meanLength = 0;
  for (double l : pre.boneLength) meanLength += l / std::max<size_t>(1, pre.boneLength.size());
  for (double l : pre.boneLength)
    pre.boneWeight.push_back(
        relativeBoneWeights ? std::clamp(meanLength * meanLength / std::max(l * l, 1e-12), 0.3, 100.0) : 1.0);
  pre.plants = detectPlants(s);
  // capsule pairs: different characters, or the same character without a shared vertex
  // (adjacent segments always touch at their joint).
  const int B = int(s.bones.size());
  for (int i = 0; i < B; i++) {
    for (int j = i + 1; j < B; j++) {
      const Bone &a = s.bones[i], &b = s.bones[j];
      if (a.character == b.character) {
        if (a.a == b.a || a.a == b.b || a.b == b.a || a.b == b.b) continue;
        // segments of one body that overlap somewhere in the reference (thighs at the hips,
        // upper arms at the chest) are the capsules' approximation, not a collision to undo
        bool overlaps = false;
        for (int f = 0; f < s.frames && !overlaps; f++) {
          const double* p = s.positions.data() + size_t(f) * s.vertices * 3;
          auto v3 = [&](int k) { return Eigen::Vector3d(p[3 * k], p[3 * k + 1], p[3 * k + 2]); };
          overlaps = closestSegmentPoints(v3(a.a), v3(a.b), v3(b.a), v3(b.b)).distance < a.radius + b.radius;
        }
        if (overlaps) continue;
      }
      pre.capsulePairs.emplace_back(i, j);
    }
  }
  // close pairs of different characters: the contacts an interaction is made of
  pre.contacts.resize(s.frames);
  for (int f = 0; f < s.frames; f++) {
    const double* p = s.positions.data() + size_t(f) * s.vertices * 3;
    for (int a = 0; a < s.vertices; a++) {
      for (int b = a + 1; b < s.vertices; b++) {
        if (s.vertexCharacter[a] == s.vertexCharacter[b]) continue;
        // two feet near each other on the floor (dance steps) are held by their plants, not
        // by a contact: holding them would pull whichever foot is free off its own bones
        if (p[3 * a + 1] - s.floorY < kFloorLevel && p[3 * b + 1] - s.floorY < kFloorLevel) continue;
        const double d = std::sqrt((p[3 * a] - p[3 * b]) * (p[3 * a] - p[3 * b]) +
                                   (p[3 * a + 1] - p[3 * b + 1]) * (p[3 * a + 1] - p[3 * b + 1]) +
                                   (p[3 * a + 2] - p[3 * b + 2]) * (p[3 * a + 2] - p[3 * b + 2]));
        if (d < pre.contactRadius)
          pre.contacts[f].push_back({a, b, d, (1 - d / pre.contactRadius) * (1 - d / pre.contactRadius)});
      }
    }
    std::vector<double> sum(s.vertices, 0.0);
    for (const auto& c : pre.contacts[f]) {
      sum[c.a] += c.weight;
      sum[c.b] += c.weight;
    }
    for (auto& c : pre.contacts[f]) c.weight /= std::max(1.0, std::max(sum[c.a], sum[c.b]));
  }
  // centre of gravity: each segment's mass at its midpoint
  pre.massWeights.resize(s.characters.size());
  for (size_t c = 0; c < s.characters.size(); c++) {
    std::vector<double> w(s.vertices, 0.0);
    double total = 0;
    for (const Bone& b : s.bones) {
      if (b.character != int(c)) continue;
      w[b.a] += 0.5 * b.mass;
      w[b.b] += 0.5 * b.mass;
      total += b.mass;
    }
    if (total <= 0) continue;
    for (int v = 0; v < s.vertices; v++)
      if (w[v] > 0) pre.massWeights[c].emplace_back(v, w[v] / total);
  }
  pre.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return pre;
}

}  // namespace duet

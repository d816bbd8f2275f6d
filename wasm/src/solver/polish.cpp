// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/polish.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>

#include "solver/parallel_tasks.h"
#include "solver/spacetime_problem.h"

namespace duet {

double boneErrorPctOf(const SceneInput& scene, const Targets& targets, const double* positions, int f0, int f1) {
  const size_t frameSize = size_t(scene.vertices) * 3;
  double err = 0;
  int count = 0;
  for (int f = f0; f <= f1; f++) {
    const double* x = positions + size_t(f) * frameSize;
    for (size_t i = 0; i < scene.bones.size(); i++) {
      const Bone& b = scene.bones[i];
      const double dx = x[3 * b.a] - x[3 * b.b], dy = x[3 * b.a + 1] - x[3 * b.b + 1],
                   dz = x[3 * b.a + 2] - x[3 * b.b + 2];
      err += std::abs(std::sqrt(dx * dx + dy * dy + dz * dz) - targets.boneLength[i]) / targets.boneLength[i];
      count++;
    }
  }
  return count ? 100.0 * err / count : 0.0;
}

double polishBarPct(const Settings& st, const Targets& targets) {
  double change = 0;
  for (double s : targets.boneScale) change = std::max(change, std::abs(s - 1.0));
  return 100.0 * st.boneErrorBar * change;
}

bool polishWindows(const SolveContext& ctx, const Targets& targets, RetargetResult& res, const ProgressFn& progress,
                   const CancelFn& cancel, RunControl* control) {
  const auto t0 = std::chrono::steady_clock::now();
  const SceneInput& scene = *ctx.scene;
  const Settings& st = *ctx.settings;
  const double bar = polishBarPct(st, targets);
  const int W = int(res.windows.size());
  if (bar <= 0 || st.polishIterations <= 0 || W == 0) return true;
  const size_t frameSize = size_t(scene.vertices) * 3;
  std::vector<char> above(W, 0);
  for (int w = 0; w < W; w++) {
    const auto [k0, k1] = res.windows[w];
    above[w] = boneErrorPctOf(scene, targets, res.positions.data(), k0, k1) > bar;
    res.windowsAbovePolishBar += above[w];
  }
  if (!res.windowsAbovePolishBar) return true;
  // a keyframe may move if every window reading it (frames k0 - 1 .. k1 + 1) is polished
  auto keyFree = [&](int w, int k) {
    for (int v = std::max(0, w - 2); v <= std::min(W - 1, w + 2); v++)
      if (!above[v] && res.windows[v].first - 1 <= k && k <= res.windows[v].second + 1) return false;
    return true;
  };
  Settings gn = st;
  gn.solver = Solver::GaussNewton;
  gn.backtracking = true;
  SolveContext gctx = ctx;
  gctx.settings = &gn;
  std::mutex mutex;  // the windows write their frames under it
  int done = 0;
  const int total = res.windowsAbovePolishBar;
  auto polish = [&](int w, const std::atomic<bool>& stop) {
    const auto [k0, k1] = res.windows[w];
    const bool even = w % 2 == 0;
    const bool free0 = even && keyFree(w, k0), free1 = even && keyFree(w, k1);
    std::vector<SpacetimeProblem::Node> nodes;
    if (k0 > 0) nodes.push_back({k0 - 1, false});
    nodes.push_back({k0, free0});
    for (int f = k0 + 1; f < k1; f++) nodes.push_back({f, true});
    nodes.push_back({k1, free1});
    if (k1 + 1 < scene.frames) nodes.push_back({k1 + 1, false});
    // the windows of one colour share no frame they write: reading res.positions needs no lock
    SpacetimeProblem p(gctx, nodes, res.positions.data());
    CancelFn c2 = [&]() { return stop.load() || (cancel && cancel()); };
    p.solve(st.polishIterations, 0, nullptr, c2);
    if (p.cancelled()) return false;
    std::vector<double> mine(size_t(k1 - k0 + 1) * frameSize);
    for (int f = k0; f <= k1; f++)
      std::copy_n(p.state().pos(f - k0 + (k0 > 0), 0), frameSize, &mine[(f - k0) * frameSize]);
    const double before = boneErrorPctOf(scene, targets, res.positions.data(), k0, k1);
    std::lock_guard<std::mutex> lock(mutex);
    done++;
    if (boneErrorPctOf(scene, targets, mine.data(), 0, k1 - k0) < before) {
      std::copy(mine.begin(), mine.end(), res.positions.begin() + size_t(k0) * frameSize);
      if (control && control->live) std::copy(mine.begin(), mine.end(), control->live + size_t(k0) * frameSize);
      res.windowsPolished++;
    }
    if (progress) progress({"polish", done, total, k0, k1});
    return true;
  };
  bool whole = true;
  for (int colour = 0; colour < 2 && whole; colour++) {
    std::vector<int> todo;
    for (int w = colour; w < W; w += 2)
      if (above[w]) todo.push_back(w);
    whole = forEachTask(int(todo.size()), res.threads,
                        [&](int i, const std::atomic<bool>& stop) { return polish(todo[i], stop); });
  }
  res.polishMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return whole;
}

}  // namespace duet

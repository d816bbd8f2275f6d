// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/separation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

#include "solver/capsules.h"
#include "solver/spacetime_problem.h"
#include "solver/terms/capsule_term.h"

namespace duet {
namespace {
// a frame takes part above this excess (metres): the bar of issue #11 is 1 mm over the input's
constexpr double kExcessM = 0.0005;
// frames either side of an overlapping one that the run frees too
constexpr int kMarginFrames = 4;
}  // namespace

std::vector<double> separationExcess(const SolveContext& ctx, const double* positions) {
  const SceneInput& sc = *ctx.scene;
  const ProblemState s(ctx, {}, positions);  // no nodes: the capsule allowance reads only the scene
  std::vector<double> excess(sc.frames, 0.0);
  for (int f = 0; f < sc.frames; f++) {
    const double* x = positions + size_t(f) * sc.vertices * 3;
    auto at = [&](int v) { return Eigen::Vector3d(x[3 * v], x[3 * v + 1], x[3 * v + 2]); };
    for (const auto& [i, j] : ctx.pre->capsulePairs) {
      const Bone &P = sc.bones[i], &Q = sc.bones[j];
      if (P.character == Q.character) continue;
      const double d = closestSegmentPoints(at(P.a), at(P.b), at(Q.a), at(Q.b)).distance;
      if (d >= P.radius * 4 + Q.radius * 4) continue;  // far apart whatever the user's scale
      excess[f] = std::max(excess[f], allowedPairDistance(s, 1.0, i, j, f) - d);
    }
  }
  return excess;
}

bool separateOverlaps(const SolveContext& ctx, RetargetResult& res, const ProgressFn& progress, const CancelFn& cancel,
                      RunControl* control) {
  const auto t0 = std::chrono::steady_clock::now();
  const SceneInput& scene = *ctx.scene;
  const Settings& st = *ctx.settings;
  if (st.separationIterations <= 0 || !st.collisions || scene.frames < 2) return true;
  const size_t frameSize = size_t(scene.vertices) * 3;
  const std::vector<double> excess = separationExcess(ctx, res.positions.data());
  // runs of frames above the bar, widened; runs that touch (their context frames) merge
  std::vector<std::pair<int, int>> runs;
  for (int f = 0; f < scene.frames; f++) {
    if (excess[f] <= kExcessM) continue;
    const int a = std::max(0, f - kMarginFrames), b = std::min(scene.frames - 1, f + kMarginFrames);
    if (!runs.empty() && a <= runs.back().second + 3)
      runs.back().second = b;
    else
      runs.emplace_back(a, b);
  }
  if (runs.empty()) return true;
  Settings sep = st;
  sep.separating = true;
  SolveContext sctx = ctx;
  sctx.settings = &sep;
  std::mutex mutex;
  std::exception_ptr failure;
  std::atomic<bool> stop{false};
  std::atomic<int> next{0};
  int done = 0;
  const int R = int(runs.size());
  auto deepest = [&](const double* p, int f0, int f1) {
    const std::vector<double> e = separationExcess(ctx, p);  // whole take: cheap next to a solve
    return *std::max_element(e.begin() + f0, e.begin() + f1 + 1);
  };
  auto solveRun = [&](int r) {
    const auto [f0, f1] = runs[r];
    std::vector<SpacetimeProblem::Node> nodes;
    for (int f = std::max(0, f0 - 2); f < f0; f++) nodes.push_back({f, false});
    for (int f = f0; f <= f1; f++) nodes.push_back({f, true});
    for (int f = f1 + 1; f <= std::min(scene.frames - 1, f1 + 2); f++) nodes.push_back({f, false});
    // runs are at least three frames apart: none writes a frame another reads
    SpacetimeProblem p(sctx, nodes, res.positions.data());
    CancelFn c2 = [&]() { return stop.load() || (cancel && cancel()); };
    p.solve(st.separationIterations, 0, nullptr, c2);
    if (p.cancelled()) return false;
    const int first = std::min(f0, 2);  // nodes before the run's first frame
    std::vector<double> mine;
    {
      std::lock_guard<std::mutex> lock(mutex);  // other runs write their frames under the lock
      mine = res.positions;
    }
    for (int f = f0; f <= f1; f++)
      std::copy_n(p.state().pos(f - f0 + first, 0), frameSize, mine.begin() + size_t(f) * frameSize);
    const double after = deepest(mine.data(), f0, f1);
    std::lock_guard<std::mutex> lock(mutex);
    done++;
    if (after < deepest(res.positions.data(), f0, f1)) {
      std::copy(mine.begin() + size_t(f0) * frameSize, mine.begin() + size_t(f1 + 1) * frameSize,
                res.positions.begin() + size_t(f0) * frameSize);
      if (control && control->live)
        std::copy(mine.begin() + size_t(f0) * frameSize, mine.begin() + size_t(f1 + 1) * frameSize,
                  control->live + size_t(f0) * frameSize);
      res.separationRuns++;
    }
    if (progress) progress({"separation", done, R, f0, f1});
    return true;
  };
  auto worker = [&]() {
    for (int i; !stop && (i = next.fetch_add(1)) < R;) {
      try {
        if (!solveRun(i)) stop = true;
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
    }
  };
  const int threads = std::max(1, std::min(res.threads, R));
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; i++) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
  res.separationMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return !stop;
}

}  // namespace duet

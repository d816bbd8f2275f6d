// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/separation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>

#include "solver/capsules.h"
#include "solver/parallel_tasks.h"
#include "solver/spacetime_problem.h"
#include "solver/terms/capsule_term.h"

namespace duet {
namespace {
// a frame takes part above this excess (metres): the bar of issue #11 is 1 mm over the input's
constexpr double kExcessM = 0.0005;
// frames either side of an overlapping one that the run frees too
constexpr int kMarginFrames = 4;
// rounds at most (each over the runs still overlapping)
constexpr int kRounds = 3;
// fixed frames either side of a run's problem (its acceleration reads two)
constexpr int kContextFrames = 2;
}  // namespace

namespace {
// The excess of a frame: how far the deepest pair of different characters comes inside its
// allowed distance (metres). allowance only answers the capsule allowance, which reads the scene,
// not the positions. The allowance is at most a pair's radius sum, so only pairs whose boxes
// overlap are measured (CapsulePairBoxes). One per thread.
class FrameExcess {
 public:
  FrameExcess(const SolveContext& ctx, const ProblemState& allowance)
      : ctx_(ctx), allowance_(allowance), pairs_(interCharacterPairs(ctx.scene->bones, ctx.pre->capsulePairs)) {
    for (size_t i = 0; i < ctx.scene->bones.size(); i++)
      radius_.push_back(ctx.targets->radiusScale[i] * ctx.scene->bones[i].radius);
  }
  // frame f, its positions at x (3 per vertex)
  double operator()(const double* x, int f) {
    const std::vector<Bone>& bones = ctx_.scene->bones;
    auto at = [&](int v) { return Eigen::Vector3d(x[3 * v], x[3 * v + 1], x[3 * v + 2]); };
    double excess = 0;
    for (int k : pairs_.overlapping(bones, x, radius_)) {
      const auto [i, j] = pairs_.pairs()[k];
      const Bone &P = bones[i], &Q = bones[j];
      const double d = closestSegmentPoints(at(P.a), at(P.b), at(Q.a), at(Q.b)).distance;
      if (d >= radius_[i] + radius_[j]) continue;
      excess = std::max(excess, allowedPairDistance(allowance_, 1.0, i, j, f) - d);
    }
    return excess;
  }

 private:
  const SolveContext& ctx_;
  const ProblemState& allowance_;
  CapsulePairBoxes pairs_;      // of different characters
  std::vector<double> radius_;  // the capsules' radii at the targets' scale
};
}  // namespace

std::vector<double> separationExcess(const SolveContext& ctx, const double* positions) {
  const SceneInput& sc = *ctx.scene;
  const ProblemState s(ctx, {}, positions);  // no nodes
  std::vector<double> excess(sc.frames, 0.0);
  FrameExcess frameExcess(ctx, s);
  for (int f = 0; f < sc.frames; f++) excess[f] = frameExcess(positions + size_t(f) * sc.vertices * 3, f);
  return excess;
}

std::vector<std::pair<int, int>> separationRuns(const std::vector<double>& excess) {
  const int F = int(excess.size());
  std::vector<std::pair<int, int>> runs;
  for (int f = 0; f < F; f++) {
    if (excess[f] <= kExcessM) continue;
    const int a = std::max(0, f - kMarginFrames), b = std::min(F - 1, f + kMarginFrames);
    // runs closer than their context frames merge: no run writes a frame another reads
    if (!runs.empty() && a <= runs.back().second + 2 * kContextFrames)
      runs.back().second = b;
    else
      runs.emplace_back(a, b);
  }
  return runs;
}

namespace {
// One round: every run of the current overlaps solved (in parallel), each kept where it lowers
// the run's deepest excess. Returns the runs kept, -1 when cancelled.
int separationRound(const SolveContext& sctx, const SolveContext& ctx, RetargetResult& res, const ProgressFn& progress,
                    const CancelFn& cancel, RunControl* control) {
  const SceneInput& scene = *ctx.scene;
  const size_t frameSize = size_t(scene.vertices) * 3;
  const std::vector<std::pair<int, int>> runs = separationRuns(separationExcess(ctx, res.positions.data()));
  const int R = int(runs.size());
  if (!R) return 0;
  std::mutex mutex;  // the runs write their frames under it
  int done = 0, kept = 0;
  const ProblemState allowance(ctx, {}, res.positions.data());  // no nodes: read-only, shared by the runs
  // the deepest excess of frames f0..f1, frame f's positions at frame(f): only the run's frames are read
  auto deepest = [&](auto&& frame, int f0, int f1) {
    FrameExcess frameExcess(ctx, allowance);
    double e = 0;
    for (int f = f0; f <= f1; f++) e = std::max(e, frameExcess(frame(f), f));
    return e;
  };
  auto solveRun = [&](int r, const std::atomic<bool>& stop) {
    const int f0 = runs[r].first, f1 = runs[r].second;  // not a structured binding: the lambdas below read them
    std::vector<SpacetimeProblem::Node> nodes;
    for (int f = std::max(0, f0 - kContextFrames); f < f0; f++) nodes.push_back({f, false});
    for (int f = f0; f <= f1; f++) nodes.push_back({f, true});
    for (int f = f1 + 1; f <= std::min(scene.frames - 1, f1 + kContextFrames); f++) nodes.push_back({f, false});
    // the problem reads only its own frames and context, which no other run writes
    SpacetimeProblem p(sctx, nodes, res.positions.data());
    CancelFn c2 = [&]() { return stop.load() || (cancel && cancel()); };
    p.solve(sctx.settings->separationIterations, 0, nullptr, c2);
    if (p.cancelled()) return false;
    const int first = std::min(f0, kContextFrames);  // nodes before the run's first frame
    auto solved = [&](int f) { return p.state().pos(f - f0 + first, 0); };
    auto before = [&](int f) { return res.positions.data() + size_t(f) * frameSize; };
    std::lock_guard<std::mutex> lock(mutex);  // other runs write their frames under the lock
    done++;
    if (deepest(solved, f0, f1) < deepest(before, f0, f1)) {
      for (int f = f0; f <= f1; f++) {
        std::copy_n(solved(f), frameSize, before(f));
        if (control && control->live) std::copy_n(solved(f), frameSize, control->live + size_t(f) * frameSize);
      }
      kept++;
    }
    if (progress) progress({"separation", done, R, f0, f1});
    return true;
  };
  return forEachTask(R, res.threads, solveRun) ? kept : -1;
}
}  // namespace

bool separateOverlaps(const SolveContext& ctx, RetargetResult& res, const ProgressFn& progress, const CancelFn& cancel,
                      RunControl* control) {
  const auto t0 = std::chrono::steady_clock::now();
  const Settings& st = *ctx.settings;
  if (st.separationIterations <= 0 || !st.collisions || ctx.scene->frames < 2) return true;
  Settings sep = st;
  sep.separating = true;
  SolveContext sctx = ctx;
  sctx.settings = &sep;
  // a round starts from the last one's result: pairs it separated may have pushed others in
  for (int round = 0; round < kRounds; round++) {
    const int kept = separationRound(sctx, ctx, res, progress, cancel, control);
    if (kept < 0) return false;
    if (kept == 0) break;
    res.separationRuns += kept;
  }
  res.separationMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return true;
}

}  // namespace duet

// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/retarget.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "solver/frame_targets.h"
#include "solver/keyframes.h"
#include "solver/multiresolution.h"
#include "solver/spacetime_problem.h"

namespace duet {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace

Retargeter::Retargeter(SceneInput scene, bool groundPoints, const ProgressFn& progress, int threads)
    : scene_(std::move(scene)), pre_(preprocess(scene_, groundPoints, progress, true, threads)) {}

std::vector<int> Retargeter::keyframes(const Settings& st) {
  const int method = int(st.keyframeMethod);
  for (const KeyCache& k : keyCache_)
    if (k.method == method && k.count == st.keyframeCount && k.maxGap == st.maxGap) return k.keys;
  const auto t0 = Clock::now();
  auto keys =
      st.keyframeMethod == KeyframeMethod::FrameDecimation
          ? frameDecimation(scene_.positions.data(), scene_.frames, scene_.vertices, st.keyframeCount, st.maxGap)
          : curveSimplification(scene_.positions.data(), scene_.frames, scene_.vertices, st.keyframeCount, st.maxGap);
  keyCache_.push_back({method, st.keyframeCount, st.maxGap, keys, msSince(t0)});
  return keys;
}

std::vector<int> windowOrder(const std::vector<std::pair<int, int>>& windows, int playhead) {
  std::vector<int> order;
  for (size_t w = 0; w < windows.size(); w++)
    if (windows[w].second > playhead) order.push_back(int(w));
  for (size_t w = 0; w < windows.size(); w++)
    if (windows[w].second <= playhead) order.push_back(int(w));
  return order;
}

std::vector<std::pair<int, int>> lv1Windows(const std::vector<int>& keys) {
  std::vector<std::pair<int, int>> w;
  for (size_t i = 0; i + 1 < keys.size(); i++)
    if (keys[i + 1] - keys[i] >= 2) w.emplace_back(keys[i], keys[i + 1]);
  return w;
}

const ReferenceMeasures& Retargeter::referenceMeasures() {
  if (!reference_) reference_ = std::make_unique<ReferenceMeasures>(measureReference(scene_, pre_));
  return *reference_;
}

RetargetResult Retargeter::run(const Settings& st, const ProgressFn& progress, const CancelFn& cancel,
                               RunControl* control, Targets* targetsOut) {
  auto setStage = [&](RunStage s) {
    if (control) control->stage.store(s);
  };
  // done or cancelled, unless the caller says it itself once it has measured (RunControl)
  auto endStage = [&](bool cancelled) {
    if (!control || !control->callerEndsStage) setStage(cancelled ? kStageCancelled : kStageDone);
  };
  const auto tStart = Clock::now();
  const int F = scene_.frames;
  // the per-frame targets are made as problems ask for their frames (frame_targets.h): the
  // playhead's chunk does not wait for the whole take's
  Targets targets = boneTargets(scene_, pre_, st);
  FrameTargets frameTargets(scene_, pre_, st, targets);
  SolveContext ctx{&scene_, &pre_, &st, &targets, &systems_, &frameTargets};
  // every frame's for the caller (the measures); not for a cancelled asynchronous run, whose
  // caller drops them and whose newer solve waits for this thread
  auto handOut = [&](bool cancelled) {
    if (!targetsOut) return;
    if (!(cancelled && control)) frameTargets.ensure(0, F - 1);
    *targetsOut = std::move(targets);
  };
  RetargetResult res;
  res.positions = scene_.positions;
  // SP and Lv0 start from the reference (contacts exact, bodies unscaled): measured to keep
  // contacts better in few iterations than starting from the naive retarget (again with
  // Anderson acceleration: MR (10,5) at +-20 % on 22_07, 0.18 vs 0.42 % bone error, 2.4 vs 8.9 mm).
  const double* initialGuess = scene_.positions.data();
  res.threads = std::max(1, st.threads);

  // one spacetime problem over the given frames, all free (SP: every frame; Lv0: keyframes)
  auto solveAllFree = [&](const std::vector<int>& frames, int iterations, const char* stage,
                          std::vector<IterationStats>& stats) {
    std::vector<SpacetimeProblem::Node> nodes;
    for (int f : frames) nodes.push_back({f, true});
    SpacetimeProblem p(ctx, nodes, initialGuess);
    int done = 0;
    CancelFn tick = [&]() {
      if (progress) progress({stage, done++, iterations});
      return cancel && cancel();
    };
    stats = p.solve(iterations, morphIterationsOf(iterations, st.morphFraction), res.positions.data(), tick);
    if (progress && !p.cancelled()) progress({stage, iterations, iterations});
    return !p.cancelled();
  };

  if (st.method == Method::SP) {
    const auto t0 = Clock::now();
    setStage(kStageLv0);
    std::vector<int> all(F);
    for (int f = 0; f < F; f++) all[f] = f;
    res.cancelled = !solveAllFree(all, st.spIterations, "sp", res.spStats);
    res.spMs = msSince(t0);
    res.totalMs = msSince(tStart);
    if (control && control->live) std::copy(res.positions.begin(), res.positions.end(), control->live);
    handOut(res.cancelled);
    endStage(res.cancelled);
    return res;
  }

  // MR: keyframes, then Lv0 chunks and Lv1 windows on one pool of threads (multiresolution.h)
  setStage(kStageKeyframes);
  auto tk = Clock::now();
  res.keyframes = keyframes(st);
  res.keyframesMs = msSince(tk);
  setStage(kStageLv0);
  try {
    runMultiresolution(ctx, targets, res, progress, cancel, control);
  } catch (...) {
    setStage(kStageError);
    throw;
  }
  res.totalMs = msSince(tStart);
  handOut(res.cancelled);
  endStage(res.cancelled);
  return res;
}

}  // namespace duet

// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/retarget.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

#include "solver/keyframes.h"
#include "solver/spacetime_problem.h"

namespace duet {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

int morphIterationsOf(int iterations, double fraction) {
  return fraction <= 0 ? 0 : std::max(1, int(std::lround(iterations * fraction)));
}

}  // namespace

Retargeter::Retargeter(SceneInput scene, bool groundPoints, const ProgressFn& progress)
    : scene_(std::move(scene)), pre_(preprocess(scene_, groundPoints, progress)) {}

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

RetargetResult Retargeter::run(const Settings& st, const ProgressFn& progress, const CancelFn& cancel,
                               RunControl* control) {
  auto setStage = [&](RunStage s) {
    if (control) control->stage.store(s);
  };
  const auto tStart = Clock::now();
  const Targets targets = makeTargets(scene_, pre_, st);
  SolveContext ctx{&scene_, &pre_, &st, &targets, &systems_};
  const int F = scene_.frames, V = scene_.vertices;
  const size_t frameSize = size_t(V) * 3;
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
    setStage(res.cancelled ? kStageCancelled : kStageDone);
    return res;
  }

  // MR: keyframes, then Lv0
  setStage(kStageKeyframes);
  auto tk = Clock::now();
  res.keyframes = keyframes(st);
  res.keyframesMs = msSince(tk);
  const std::vector<int>& keys = res.keyframes;
  auto t0 = Clock::now();
  setStage(kStageLv0);
  if (!solveAllFree(keys, st.lv0Iterations, "lv0", res.lv0Stats)) {
    res.cancelled = true;
    res.lv0Ms = msSince(t0);
    res.totalMs = msSince(tStart);
    setStage(kStageCancelled);
    return res;
  }
  // interpolate the keyframe displacements into the in-between frames: cubic Hermite with
  // Catmull-Rom tangents m_i = (d_{i+1} - d_{i-1}) / (t_{i+1} - t_{i-1}) (one-sided at the ends),
  // so the displacement is C1 across keyframes and the fixed context frames either side of a
  // window border lie on one smooth curve (linear interpolation kinks at every keyframe, and both
  // windows were held to that kink). The displacement is from the naive retarget, as in the
  // temporal terms: the in-between frames start with the input's detail at the scaled size
  // (from the input, they carried its unscaled detail, and Lv1's few iterations kept much of it)
  const std::vector<double>& origin = targets.naive;
  auto disp = [&](int k, size_t q) { return res.positions[k * frameSize + q] - origin[k * frameSize + q]; };
  const int K = int(keys.size());
  for (int i = 0; i + 1 < K; i++) {
    const int k0 = keys[i], k1 = keys[i + 1];
    const int km = keys[std::max(0, i - 1)], kp = keys[std::min(K - 1, i + 2)];
    const double h = k1 - k0;
    for (int f = k0 + 1; f < k1; f++) {
      const double a = double(f - k0) / h, a2 = a * a, a3 = a2 * a;
      const double h00 = 2 * a3 - 3 * a2 + 1, h10 = a3 - 2 * a2 + a, h01 = -2 * a3 + 3 * a2, h11 = a3 - a2;
      for (size_t q = 0; q < frameSize; q++) {
        const double d0 = disp(k0, q), d1 = disp(k1, q);
        const double m0 = (disp(k1, q) - disp(km, q)) / double(k1 - km);
        const double m1 = (disp(kp, q) - disp(k0, q)) / double(kp - k0);
        res.positions[f * frameSize + q] =
            origin[f * frameSize + q] + h00 * d0 + h10 * h * m0 + h01 * d1 + h11 * h * m1;
      }
    }
  }
  // planted vertices of in-between frames sit at their plant targets in the preview too
  for (int f = 0; f < F; f++)
    for (int v = 0; v < V; v++)
      if (targets.planted[size_t(f) * V + v])
        std::copy_n(&targets.plantTarget[(size_t(f) * V + v) * 3], 3, &res.positions[(size_t(f) * V + v) * 3]);
  res.preview = res.positions;
  res.lv0Ms = msSince(t0);

  // Lv1 windows, each picked when a thread is free: the first pending one from the playhead, red
  // and black. Even windows are solved between the preview's context frames; an odd window only
  // once both its neighbours are solved, so its context frames (k0 - 1, k1 + 1) are their solved
  // frames: each border is solved once against the motion really on its other side, as the
  // paper's overlap (the previous window's last frames held fixed in the acceleration energy).
  // An even window's context is always the preview (its odd neighbours wait for it), so the
  // result does not depend on the threads or the playhead; an odd window under the playhead has
  // its neighbours solved first.
  res.windows = lv1Windows(keys);
  res.lv1Stats.resize(res.windows.size());
  const int W = int(res.windows.size());
  if (control && control->live) std::copy(res.preview.begin(), res.preview.end(), control->live);
  const bool liveStates = control && control->windowState && control->windowCapacity >= W;
  if (liveStates) std::fill(control->windowState, control->windowState + W, int32_t(kWindowPending));
  setStage(kStageLv1);
  t0 = Clock::now();
  std::vector<char> taken(W, 0), solved(W, 0);
  std::atomic<bool> stop{false};
  std::mutex report;
  int finished = 0;
  std::exception_ptr failure;
  std::condition_variable windowSolved;
  auto halt = [&]() {  // under the lock
    stop = true;
    windowSolved.notify_all();
  };
  auto ready = [&](int w) { return w % 2 == 0 || ((w == 0 || solved[w - 1]) && (w + 1 == W || solved[w + 1])); };
  // under the lock: the first window from the playhead that can start, or an even neighbour
  // that an odd window before it waits for; -1 if none can start now
  auto next = [&]() {
    const int playhead = control ? control->playhead.load() : st.playhead;
    for (int w : windowOrder(res.windows, playhead)) {
      if (taken[w]) continue;
      if (ready(w)) return w;
      for (int n : {w - 1, w + 1})
        if (n >= 0 && n < W && !taken[n]) return n;
    }
    return -1;
  };
  auto pick = [&]() {
    std::unique_lock<std::mutex> lock(report);
    for (;;) {
      if (stop.load() || std::all_of(taken.begin(), taken.end(), [](char t) { return t != 0; })) return -1;
      const int w = next();
      if (w >= 0) {
        taken[w] = 1;
        if (liveStates) __atomic_store_n(&control->windowState[w], int32_t(kWindowSolving), __ATOMIC_SEQ_CST);
        return w;
      }
      windowSolved.wait(lock);  // an odd window waits for a neighbour in progress
    }
  };
  auto worker = [&]() {
    for (;;) {
      if (stop.load()) return;
      const int w = pick();
      if (w < 0) return;
      const auto [k0, k1] = res.windows[w];
      try {
        std::vector<SpacetimeProblem::Node> nodes;
        if (k0 > 0) nodes.push_back({k0 - 1, false});
        nodes.push_back({k0, false});
        for (int f = k0 + 1; f < k1; f++) nodes.push_back({f, true});
        nodes.push_back({k1, false});
        if (k1 + 1 < F) nodes.push_back({k1 + 1, false});
        // free frames start from the preview (no other window writes them); context frames are
        // the preview's for an even window, its solved neighbours' for an odd one
        SpacetimeProblem p(ctx, nodes, res.positions.data());
        CancelFn c = [&]() { return stop.load() || (cancel && cancel()); };
        auto stats = p.solve(st.lv1Iterations, 0, res.positions.data(), c);
        std::lock_guard<std::mutex> lock(report);
        if (p.cancelled()) {
          halt();
          return;
        }
        res.lv1Stats[w] = std::move(stats);
        finished++;
        solved[w] = 1;
        windowSolved.notify_all();
        if (control && control->live)
          std::copy(res.positions.begin() + (k0 + 1) * frameSize, res.positions.begin() + k1 * frameSize,
                    control->live + (k0 + 1) * frameSize);
        if (liveStates) __atomic_store_n(&control->windowState[w], int32_t(kWindowSolved), __ATOMIC_SEQ_CST);
        if (progress) progress({"lv1", finished, W, k0 + 1, k1 - 1});
      } catch (...) {
        std::lock_guard<std::mutex> lock(report);
        if (!failure) failure = std::current_exception();
        halt();
        return;
      }
    }
  };
  const int threads = std::min<int>(res.threads, std::max(1, W));
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;  // this thread is one of the workers
    for (int i = 1; i < threads; i++) pool.emplace_back(worker);
    worker();
    for (auto& th : pool) th.join();
  }
  if (failure) {
    setStage(kStageError);
    std::rethrow_exception(failure);
  }
  res.cancelled = stop.load() && finished < W;
  res.lv1Ms = msSince(t0);
  res.totalMs = msSince(tStart);
  setStage(res.cancelled ? kStageCancelled : kStageDone);
  return res;
}

}  // namespace duet

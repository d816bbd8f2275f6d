// SPDX-License-Identifier: GPL-3.0-or-later
#include "solver/multiresolution.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "solver/frame_targets.h"
#include "solver/lv0_chunks.h"
#include "solver/lv0_preview.h"
#include "solver/polish.h"
#include "solver/separation.h"
#include "solver/spacetime_problem.h"

namespace duet {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Lv0's statistics over its chunks: energies summed, bone error weighted by the chunk's keys.
void mergeStats(std::vector<IterationStats>& into, const std::vector<IterationStats>& add, int addKeys,
                int keysSoFar) {
  if (into.empty()) {
    into = add;
    return;
  }
  // chunks above the bone error bar iterate longer: a stopped chunk stays at its last iteration
  const size_t n = std::max(into.size(), add.size());
  const IterationStats lastInto = into.back();
  into.resize(n, lastInto);
  for (size_t i = 0; i < n && !add.empty(); i++) {
    IterationStats& a = into[i];
    const IterationStats& b = add[std::min(i, add.size() - 1)];
    a.boneErrorPct = (a.boneErrorPct * keysSoFar + b.boneErrorPct * addKeys) / double(keysSoFar + addKeys);
    if (a.energy >= 0 && b.energy >= 0) a.energy += b.energy;
    a.ms = std::max(a.ms, b.ms);
    a.activeCollisions += b.activeCollisions;
    a.activeBalance += b.activeBalance;
    for (size_t t = 0; t < a.termEnergy.size() && t < b.termEnergy.size(); t++) a.termEnergy[t] += b.termEnergy[t];
  }
}

}  // namespace

int morphIterationsOf(int iterations, double fraction) {
  return fraction <= 0 ? 0 : std::max(1, int(std::lround(iterations * fraction)));
}

void runMultiresolution(const SolveContext& ctx, const Targets& targets, RetargetResult& res,
                        const ProgressFn& progress, const CancelFn& cancel, RunControl* control) {
  const SceneInput& scene = *ctx.scene;
  const Settings& st = *ctx.settings;
  const int V = scene.vertices;
  const size_t frameSize = size_t(V) * 3;
  const std::vector<int>& keys = res.keyframes;
  const int K = int(keys.size());
  const std::vector<Lv0Chunk> chunks = lv0Chunks(K, st.lv0Chunk, st.lv0Overlap);
  const int C = int(chunks.size());
  res.lv0Chunks = C;
  std::vector<int> keyChunk(K, 0);
  for (int c = 0; c < C; c++)
    for (int i = chunks[c].ownFirst; i <= chunks[c].ownLast; i++) keyChunk[i] = c;
  res.windows = lv1Windows(keys);
  const int W = int(res.windows.size());
  res.lv1Stats.resize(W);
  std::vector<int> windowKey, segmentWindow(std::max(0, K - 1), -1);  // window -> its k0's key index, and back
  for (int i = 0; i + 1 < K; i++)
    if (keys[i + 1] - keys[i] >= 2) {
      segmentWindow[i] = int(windowKey.size());
      windowKey.push_back(i);
    }
  // written frame by frame as chunks and segments are solved (no whole-take copy before the
  // playhead's chunk); what a cancelled run leaves unwritten is the reference, as it always was
  res.preview.resize(scene.positions.size());
  std::vector<char> previewWritten(scene.frames, 0);
  const bool liveStates = control && control->windowState && control->windowCapacity >= W;
  if (liveStates) std::fill(control->windowState, control->windowState + W, int32_t(kWindowPending));
  const auto setState = [&](int w, int s) {
    if (liveStates) __atomic_store_n(&control->windowState[w], s, __ATOMIC_SEQ_CST);
  };

  // The final preview of segment i (lv0_preview.h): needs the Lv0 result of keys i-1..i+2.
  const double* ref = scene.positions.data();
  // the rows of the four keyframes segment i reads (key indices i - 1 .. i + 2, clamped; keyRow(j):
  // key j's positions), their frames' targets made
  auto segmentRows = [&](int i, auto&& keyRow, const double* rows[4]) {
    if (ctx.frameTargets) ctx.frameTargets->ensure(keys[std::max(0, i - 1)], keys[std::min(K - 1, i + 2)]);
    for (int j = 0; j < 4; j++) rows[j] = keyRow(std::clamp(i - 1 + j, 0, K - 1));
  };
  auto previewSegment = [&](int i) {
    double* out = res.preview.data();
    const int k0 = keys[i], k1 = keys[i + 1];
    const double* rows[4];
    segmentRows(
        i, [&](int j) { return out + size_t(keys[j]) * frameSize; }, rows);
    hermiteSegment(scene, targets, keys, i, rows, out);
    for (int f = k0 + 1; f < k1; f++) previewWritten[f] = 1;
    std::copy(out + size_t(k0) * frameSize, out + size_t(k1 + 1) * frameSize, res.positions.begin() + k0 * frameSize);
    if (control && control->live)
      std::copy(out + size_t(k0) * frameSize, out + size_t(k1 + 1) * frameSize, control->live + k0 * frameSize);
  };

  // tight contacts, the penalty method's continuation: a chunk above the bone error bar after
  // lv0 iterations runs on in stages of kBoneStage iterations, each with the bone weight times
  // boneWeightAboveBar once more, until it is below the bar or at lv0Max; level k is the
  // objective of stage k (0: the settings'), and a window takes the higher of its keys' levels
  constexpr int kBoneStage = 5;
  const int levels =
      1 + (st.boneWeightAboveBar > 1 ? std::max(0, st.lv0MaxIterations - st.lv0Iterations) : 0) / kBoneStage;
  std::vector<Settings> levelSettings(levels, st);
  std::vector<SolveContext> levelCtx(levels, ctx);
  for (int k = 0; k < levels; k++) {
    levelSettings[k].weights.bone *= std::pow(st.boneWeightAboveBar, k);
    levelCtx[k].settings = &levelSettings[k];
  }
  std::vector<int> keyLevel(K, 0);  // written under the lock before any window reads it

  std::mutex mutex;
  std::condition_variable wake;
  std::vector<char> chunkState(C, 0), segmentDone(std::max(0, K - 1), 0), taken(W, 0), solved(W, 0);
  int chunksDone = 0, windowsDone = 0, keysMerged = 0;
  bool stop = false, lv1Started = false;
  std::exception_ptr failure;
  const auto tLv0 = Clock::now();
  Clock::time_point tLv1 = tLv0;
  auto chunkDone = [&](int c) { return chunkState[c] == 2; };
  // key indices [a, b] clamped, all solved?
  auto keysSolved = [&](int a, int b) {
    a = std::max(0, a), b = std::min(K - 1, b);
    for (int c = keyChunk[a]; c <= keyChunk[b]; c++)
      if (!chunkDone(c)) return false;
    return true;
  };
  auto segmentsReady = [&](int i) {  // a window reads the preview of its segment and its neighbours'
    for (int j = std::max(0, i - 1); j <= std::min(K - 2, i + 1); j++)
      if (!segmentDone[j]) return false;
    return true;
  };
  // after chunk c: every segment whose keys are now solved gets its preview (under the lock)
  auto publishPreviews = [&](int c) {
    for (int i = std::max(0, chunks[c].ownFirst - 2); i <= std::min(K - 2, chunks[c].ownLast + 1); i++) {
      if (segmentDone[i] || !keysSolved(i - 1, i + 2)) continue;
      previewSegment(i);
      segmentDone[i] = 1;
      if (segmentWindow[i] >= 0) setState(segmentWindow[i], kWindowPreviewed);
    }
    if (K == 1) {  // one keyframe, no segment: its frame is the result, and the live buffer's
      std::copy_n(res.preview.begin(), frameSize, res.positions.begin());
      if (control && control->live) std::copy_n(res.preview.begin(), frameSize, control->live);
    }
  };
  // A chunk that runs on in bone stages shows its keyframes as its lv0 iterations left them
  // (a draft, lv0_preview.h) on the segments it holds whole that no final preview has reached:
  // to the live buffer only, so the results are those of a run without drafts (under the lock)
  const bool drafts = liveStates && control->live;
  auto publishDraft = [&](const Lv0Chunk& ch, const ProblemState& from) {
    const int lo = ch.first == 0 ? 0 : ch.first + 1, hi = ch.last == K - 1 ? K - 2 : ch.last - 2;
    double* live = control->live;
    for (int i = lo; i <= hi; i++) {
      if (segmentDone[i]) continue;
      const double* rows[4];
      segmentRows(
          i, [&](int j) { return from.pos(j - ch.first, 0); }, rows);
      hermiteSegment(scene, targets, keys, i, rows, live);
      for (int j : {i, i + 1})  // a keyframe a final preview wrote stays
        if ((j == 0 || !segmentDone[j - 1]) && (j > K - 2 || !segmentDone[j]))
          std::copy_n(rows[j - i + 1], frameSize, live + size_t(keys[j]) * frameSize);
      const int w = segmentWindow[i];
      if (w >= 0 && control->windowState[w] == kWindowPending) setState(w, kWindowDrafted);
    }
  };
  // Lv1 red and black: an even window is solved between the preview's context frames; an odd
  // window only once both its neighbours are solved, so its context frames (k0 - 1, k1 + 1) are
  // their solved frames: each border is solved once against the motion really on its other side,
  // as the paper's overlap (the previous window's last frames held fixed in the acceleration
  // energy). An even window's context is always the preview (its odd neighbours wait for it), so
  // the result does not depend on the threads or the playhead.
  auto neighboursSolved = [&](int w) {
    return w % 2 == 0 || ((w == 0 || solved[w - 1]) && (w + 1 == W || solved[w + 1]));
  };
  auto takeWindow = [&](int w) -> void {
    taken[w] = 1;
    setState(w, kWindowSolving);
    if (!lv1Started) tLv1 = Clock::now();
    lv1Started = true;
  };
  struct Task {
    int kind, index;  // kind: 0 wait, 1 chunk, 2 window, -1 no work left
  };
  auto pick = [&]() -> Task {
    const int playhead = control ? control->playhead.load() : st.playhead;
    bool open = false;
    for (int w : windowOrder(res.windows, playhead)) {
      if (taken[w]) continue;
      open = true;
      const int i = windowKey[w];
      if (segmentsReady(i) && neighboursSolved(w)) {
        takeWindow(w);
        return {2, w};
      }
      if (segmentsReady(i))  // an odd window under the playhead: its even neighbours first
        for (int n : {w - 1, w + 1})
          if (n >= 0 && n < W && !taken[n] && segmentsReady(windowKey[n])) {
            takeWindow(n);
            return {2, n};
          }
      const int a = std::max(0, i - 2), b = std::min(K - 1, i + 3);
      for (int c = keyChunk[a]; c <= keyChunk[b]; c++)
        if (chunkState[c] == 0) {
          chunkState[c] = 1;
          return {1, c};
        }
    }
    for (int c = 0; c < C; c++)
      if (chunkState[c] == 0) {
        chunkState[c] = 1;
        return {1, c};
      }
    return {open || chunksDone < C ? 0 : -1, -1};
  };

  auto solveChunk = [&](int c) {
    const Lv0Chunk& ch = chunks[c];
    std::vector<SpacetimeProblem::Node> nodes;
    for (int i = ch.first; i <= ch.last; i++) nodes.push_back({keys[i], true});
    // Lv0 starts from the reference (contacts exact, bodies unscaled): measured to keep contacts
    // better in few iterations than starting from the naive retarget (again with Anderson
    // acceleration: MR (10,5) at +-20 % on 22_07, 0.18 vs 0.42 % bone error, 2.4 vs 8.9 mm)
    SpacetimeProblem p(ctx, nodes, ref);
    CancelFn c2 = [&]() { return stop || (cancel && cancel()); };
    // keyframes above the bone error bar after lv0 iterations (tight contacts: local-global
    // converges slowly there, and Lv1 holds every window to its keyframes) run on to lv0Max, in
    // one solve (Anderson's history kept); decided once, at lv0, so inputs a hair apart (an FBX
    // and its BVH) take the same iterations unless they straddle the bar exactly there
    const double bar = polishBarPct(st, targets);
    // with boneWeightAboveBar 1 the same problem runs on (Anderson's history kept)
    const int iterations = bar > 0 && levels == 1 ? std::max(st.lv0Iterations, st.lv0MaxIterations) : st.lv0Iterations;
    auto below = [&](const IterationStats& is) { return is.iteration == st.lv0Iterations && is.boneErrorPct <= bar; };
    auto stats = p.solve(iterations, morphIterationsOf(st.lv0Iterations, st.morphFraction), nullptr, c2, below);
    if (p.cancelled()) return false;
    // local-global's fixed point itself is above the bar there (the contacts pull the bones:
    // BENCHMARKS.md, "Tight contacts, second part"), so more iterations of the same objective
    // cannot reach it: each stage starts from the last one's result with a heavier bone weight
    // (its statistics' energies are of that stage's objective)
    std::unique_ptr<SpacetimeProblem> staged;
    int level = 0;
    // the stage reads only its keyframes: a buffer of the chunk's frames, not a copy of the take
    // (24 MB on 10 minutes, per stage and chunk: the playhead's first window waited for it)
    const int spanFirst = keys[ch.first];
    std::vector<double> start;
    while (bar > 0 && level + 1 < levels && (staged ? staged->boneErrorPct() : p.boneErrorPct()) > bar) {
      start.assign(size_t(keys[ch.last] - spanFirst + 1) * frameSize, 0.0);
      const ProblemState& from = staged ? staged->state() : p.state();
      if (!staged && drafts) {  // before the first stage
        std::lock_guard<std::mutex> lock(mutex);
        publishDraft(ch, from);
      }
      for (int i = ch.first; i <= ch.last; i++)
        std::copy_n(from.pos(i - ch.first, 0), frameSize, start.begin() + size_t(keys[i] - spanFirst) * frameSize);
      staged = std::make_unique<SpacetimeProblem>(levelCtx[++level], nodes, start.data(), spanFirst);
      const IterationStats last = stats.empty() ? IterationStats{} : stats.back();  // lv0 may be 0
      for (IterationStats is : staged->solve(kBoneStage, 0, nullptr, c2)) {
        is.iteration += last.iteration;
        is.ms += last.ms;
        stats.push_back(is);
      }
      if (staged->cancelled()) return false;
    }
    const ProblemState& solvedState = staged ? staged->state() : p.state();
    std::lock_guard<std::mutex> lock(mutex);
    for (int i = ch.ownFirst; i <= ch.ownLast; i++) keyLevel[i] = level;
    for (int i = ch.ownFirst; i <= ch.ownLast; i++) {
      std::copy_n(solvedState.pos(i - ch.first, 0), frameSize, res.preview.begin() + size_t(keys[i]) * frameSize);
      previewWritten[keys[i]] = 1;
    }
    mergeStats(res.lv0Stats, stats, ch.ownLast - ch.ownFirst + 1, keysMerged);
    keysMerged += ch.ownLast - ch.ownFirst + 1;
    chunkState[c] = 2;
    chunksDone++;
    publishPreviews(c);
    if (chunksDone == C) {
      res.lv0Ms = msSince(tLv0);
      if (control) control->stage.store(kStageLv1);
    }
    if (progress) progress({"lv0", chunksDone, C});
    return true;
  };
  auto solveWindow = [&](int w) {
    const auto [k0, k1] = res.windows[w];
    std::vector<SpacetimeProblem::Node> nodes;
    if (k0 > 0) nodes.push_back({k0 - 1, false});
    nodes.push_back({k0, false});
    for (int f = k0 + 1; f < k1; f++) nodes.push_back({f, true});
    nodes.push_back({k1, false});
    if (k1 + 1 < scene.frames) nodes.push_back({k1 + 1, false});
    // free frames start from the preview (final: segmentsReady; no other window writes them);
    // context frames are the preview's for an even window, its solved neighbours' for an odd one
    // between keyframes of a chunk that ran on with heavier bone weights: its last objective
    const int i = windowKey[w];
    SpacetimeProblem p(levelCtx[std::max(keyLevel[i], keyLevel[i + 1])], nodes, res.positions.data());
    CancelFn c2 = [&]() { return stop || (cancel && cancel()); };
    auto stats = p.solve(st.lv1Iterations, 0, res.positions.data(), c2);
    if (p.cancelled()) return false;
    std::lock_guard<std::mutex> lock(mutex);
    res.lv1Stats[w] = std::move(stats);
    windowsDone++;
    solved[w] = 1;
    if (control && control->live)
      std::copy(res.positions.begin() + (k0 + 1) * frameSize, res.positions.begin() + k1 * frameSize,
                control->live + (k0 + 1) * frameSize);
    setState(w, kWindowSolved);
    if (progress) progress({"lv1", windowsDone, W, k0 + 1, k1 - 1});
    return true;
  };
  auto worker = [&]() {
    for (;;) {
      Task t{0, -1};
      {
        std::unique_lock<std::mutex> lock(mutex);
        for (;;) {
          if (stop) return;
          t = pick();
          if (t.kind != 0) break;
          wake.wait(lock);
        }
      }
      if (t.kind < 0) return;
      bool ok = false;
      try {
        ok = t.kind == 1 ? solveChunk(t.index) : solveWindow(t.index);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (!ok) stop = true;
      wake.notify_all();
    }
  };
  const int threads = std::max(1, std::min(res.threads, std::max(C, W)));
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;  // this thread is one of the workers
    for (int i = 1; i < threads; i++) pool.emplace_back(worker);
    worker();
    for (auto& th : pool) th.join();
  }
  if (failure) std::rethrow_exception(failure);
  for (int f = 0; f < scene.frames; f++)
    if (!previewWritten[f])
      std::copy_n(scene.positions.begin() + size_t(f) * frameSize, frameSize,
                  res.preview.begin() + size_t(f) * frameSize);
  res.cancelled = stop && (windowsDone < W || chunksDone < C);
  if (chunksDone < C) res.lv0Ms = msSince(tLv0);
  res.lv1Ms = lv1Started ? msSince(tLv1) : 0;
  // the polish, the separation pass and the measures read every frame's targets
  if (!res.cancelled && ctx.frameTargets) ctx.frameTargets->ensure(0, scene.frames - 1);
  // the Gauss-Newton polish of windows still above the bone error bar (polish.h)
  if (!res.cancelled && !polishWindows(ctx, targets, res, progress, cancel, control)) res.cancelled = true;
  // the frames still overlapping, at the separation weight (separation.h)
  if (!res.cancelled && !separateOverlaps(ctx, res, progress, cancel, control)) res.cancelled = true;
}

}  // namespace duet

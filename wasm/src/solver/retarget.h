// Duet solver - the retargeting method: SP (one spacetime problem over the whole clip, the
// baseline of Ho et al. 2010) and MR (the paper's multiresolution method: Lv0 on keyframes,
// then Lv1 windows between consecutive keyframes, keyframes fixed, solved in parallel).
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Lv1's initial guess is the reference plus the keyframe displacements interpolated by cubic
// Hermite curves with Catmull-Rom tangents (interpolating postures would lose the reference's
// detail between keyframes; a linear interpolation kinks at every keyframe), and each window
// sees the frame just outside it on either side as fixed context in its acceleration term, so
// velocity stays continuous across window borders. Results do not depend on the thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "engine_codes.h"  // generated from core/solver/engine-codes.js (build/*/generated)
#include "solver/metrics.h"
#include "solver/naive_measures.h"
#include "solver/preprocess.h"
#include "solver/prop_metrics.h"
#include "solver/spacetime_problem.h"
#include "solver/targets.h"
#include "solver/types.h"

namespace duet {

struct RetargetResult {
  std::vector<double> positions;             // frames * vertices * 3: the solved motion
  FrameArray preview;                        // MR: the Lv0 keyframes with interpolated in-betweens
  std::vector<int> keyframes;                // MR
  std::vector<std::pair<int, int>> windows;  // MR: [k0, k1] of each Lv1 window
  std::vector<IterationStats> spStats, lv0Stats;
  std::vector<std::vector<IterationStats>> lv1Stats;  // per window
  // lv0Ms: from the start of Lv0 to its last chunk; lv1Ms: from the first window taken to the end (they overlap
  // when Lv0 has several chunks); lv0Chunks: how many
  double keyframesMs = 0, lv0Ms = 0, lv1Ms = 0, spMs = 0, totalMs = 0;
  int lv0Chunks = 0;
  // MR's polish (polish.h): windows above the bone error bar, those re-solved, and its time
  int windowsAbovePolishBar = 0, windowsPolished = 0;
  double polishMs = 0;
  // MR's separation pass (separation.h): runs of frames re-solved, and its time
  int separationRuns = 0;
  double separationMs = 0;
  int threads = 1;
  bool cancelled = false;
};

// Live control of a run from another thread (the browser's solver worker): the playhead picks
// the next Lv1 window (the first pending one from the playhead in playback order), and live
// results land in caller-owned memory as soon as they are final.
struct RunControl {
  std::atomic<int> playhead{0};
  double* live = nullptr;  // frames * vertices * 3: Lv0 drafts, the Lv0 preview, then each solved window
  // per window: a WindowState (engine_codes.h): pending, drafted (a draft of its preview, frames
  // k0..k1, is in live: lv0_preview.h), previewed (its final preview is), solving, solved; sized by the caller
  int32_t* windowState = nullptr;
  int windowCapacity = 0;
  // a RunStage (engine_codes.h, from core/solver/engine-codes.js); lv0: Lv1 windows may already run
  // beside later chunks; lv1: every chunk of Lv0 done
  std::atomic<int> stage{kStageIdle};
  // The caller measures the result after run() and stores done or cancelled itself: a reader joins
  // the run once the stage says it stopped, and in WASM a thread the measures start begins only
  // when the module's main thread takes it up, which it cannot while it waits in that join.
  bool callerEndsStage = false;
};

class Retargeter {
 public:
  // threads: workers for the preprocessing's per-frame mesh and Laplacian (preprocess.h)
  explicit Retargeter(SceneInput scene, bool groundPoints = true, const ProgressFn& progress = nullptr,
                      int threads = 1);

  const SceneInput& scene() const { return scene_; }
  const Preprocessed& preprocessed() const { return pre_; }

  std::vector<int> keyframes(const Settings& settings);  // cached per (method, count, maxGap)
  // targetsOut: the run's targets (makeTargets) are moved there at the end, for the caller's
  // measures (a long take's are 50 MB and cost a pass over every frame: made once per run, the
  // per-frame part as the problems ask for it; a cancelled run with control hands out only those)
  RetargetResult run(const Settings& settings, const ProgressFn& progress = nullptr, const CancelFn& cancel = nullptr,
                     RunControl* control = nullptr, Targets* targetsOut = nullptr);
  // the measures' reference-only part (metrics.h), made by the first run's measures and kept: a
  // re-solve's are then the motions' own (on a long take the contact search is V^2 per frame)
  const ReferenceMeasures& referenceMeasures();
  // the input's balance measure, kept the same way (prop_metrics.h)
  InputBalance& inputBalance() { return inputBalance_; }
  // the naive retarget's measures, kept with the scales they were made under (naive_measures.h)
  NaiveMeasures& naiveMeasures() { return naiveMeasures_; }

 private:
  SceneInput scene_;
  Preprocessed pre_;
  SystemCache systems_;  // factorised constant systems, reused across runs (e.g. slider moves)
  struct KeyCache {
    int method, count, maxGap;
    std::vector<int> keys;
    double ms;
  };
  std::vector<KeyCache> keyCache_;
  std::unique_ptr<ReferenceMeasures> reference_;
  InputBalance inputBalance_;
  NaiveMeasures naiveMeasures_;
};

// Lv1 windows in playback order from the playhead, wrapping around to the start.
std::vector<int> windowOrder(const std::vector<std::pair<int, int>>& windows, int playhead);

// Lv1 windows of a keyframe list: [k0, k1] for consecutive keyframes with frames between them.
std::vector<std::pair<int, int>> lv1Windows(const std::vector<int>& keyframes);

}  // namespace duet

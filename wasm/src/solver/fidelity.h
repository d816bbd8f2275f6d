// Duet solver - fidelity measures: a retarget that has nothing to do must return its input, and
// one that has work to do must keep what the input's motion holds (its detail, its still feet,
// no seams where the Lv1 windows meet). Units: metres, seconds; positions at the solver's frames.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// identity*Mm       only when every scale is 1 and there are no edits: |x - x_ref| over every
//                   frame and vertex, max and mean (mm).
// inputFootSlide*   per plant phase of each contact vertex, the REFERENCE's largest horizontal
//                   distance from its phase-start position; mean and max over phases (mm). The
//                   input's own skate inside its plants: what cleanFootSkate would take out.
// plantSpeed*       the reference contact vertex's speed inside its detected phases,
//                   |p(i+1) - p(i-1)| / (2 dt) (one-sided at the clip ends), mean over the phase
//                   frames and max (m/s).
// detailKept*       hf(x) = x - MA(x): each vertex trajectory minus its centred moving average
//                   over kDetailSeconds (the window shrinks symmetrically at the clip ends).
//                   Against the naive retarget N (the input in each character's scaled frame):
//                     kept(X) = 1 - sqrt(sum |hf(X) - hf(N)|^2) / sqrt(sum |hf(N)|^2)
//                   over all vertices and frames (1: the detail is all there; naive: 1 by
//                   construction). Interpolation: the result's keyframe postures interpolated
//                   linearly in between (the paper's plain Lv1 start), MR only.
// borderRatio       a_f = (x_{f+1} - 2 x_f + x_{f-1}) / dt^2 (m/s^2), jump J_f = mean over vertices
//                   of (|a_f - a_{f-1}| + |a_{f+1} - a_f|) / 2 (m/s^2 per frame: the change of
//                   acceleration into and out of frame f): the mean of J over keyframes shared by two Lv1
//                   windows against its mean over frames whose f-2..f+2 lie in one window (MR
//                   only). referenceBorderRatio: the same frames of the input, which has no seams
//                   (keyframes sit where the motion turns, so it need not be 1).
#pragma once

#include <string>

#include "solver/preprocess.h"
#include "solver/retarget.h"
#include "solver/targets.h"
#include "solver/types.h"

namespace duet {

constexpr double kDetailSeconds = 0.2;  // moving-average window of the detail measure

struct Fidelity {
  bool identity = false;
  double identityMaxMm = 0, identityMeanMm = 0;
  int plantPhases = 0;
  double inputFootSlideMm = 0, inputFootSlideMaxMm = 0;
  double plantSpeedMean = 0, plantSpeedMax = 0;
  double detailKept = 1, detailKeptNaive = 1, detailKeptInterpolation = -1;  // -1: not measured
  int borders = 0;
  double borderRatio = -1, referenceBorderRatio = -1;  // -1: not measured
};

// True when the settings ask for no change at all: every scale 1, no posture edits.
bool isIdentity(const Settings& settings);

Fidelity measureFidelity(const SceneInput& scene, const Preprocessed& pre, const Targets& targets,
                         const Settings& settings, const RetargetResult& result);

// The report with "fidelity":{...} added as its last field (report: a JSON object).
std::string withFidelity(const std::string& report, const Fidelity& fidelity);

}  // namespace duet

// Duet solver - MR's polish: a few Gauss-Newton iterations on the Lv1 windows whose bone error
// stays above a bar after local-global, so tight contacts (where local-global converges slowly)
// reach the bone error Gauss-Newton reaches, while the rest of the take costs nothing more.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// The bar is Settings::boneErrorBar times the largest bone scale change, in percent of the
// bone length (0.02: 0.2 % at +-10 %, 0.4 % at +-20 %, issue #13's goal); a window's bone error
// is the mean over its frames k0..k1 (keyframes included: Lv0 is often the limit). Red and
// black as Lv1 (multiresolution.h): the even windows above the bar first, with their keyframes
// free where every window that reads that keyframe (as its own frame or its context) is
// polished too; then the odd ones, keyframes held, between their neighbours' polished frames.
// A window's polish keeps a result only if it lowers the window's bone error.
#pragma once

#include "solver/retarget.h"

namespace duet {

// Mean relative bone length error (percent) of frames f0..f1 of positions.
double boneErrorPctOf(const SceneInput& scene, const Targets& targets, const double* positions, int f0, int f1);

// The bar in percent (0: no polish).
double polishBarPct(const Settings& st, const Targets& targets);

// Polishes res.positions (and control->live) window by window; fills res.windowsAbovePolishBar,
// windowsPolished and polishMs. Returns false when cancelled.
bool polishWindows(const SolveContext& ctx, const Targets& targets, RetargetResult& res, const ProgressFn& progress,
                   const CancelFn& cancel, RunControl* control);

}  // namespace duet

// Duet solver - MR's separation pass: the frames whose capsules of different characters still
// overlap deeper than the capsule term allows after Lv1 (and the polish) are solved once more,
// with the collision weight raised to Weights::separation, so the rest of the take keeps the
// objective it was solved with.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Why: a user's rig with limbs 1.4x the capture's sweeps them through the other performer's
// between keyframes (CMU 22_17: the two right forearms 46 mm apart where their capsules need 97),
// and a rig's fatter skin presses into a clasp the capture holds at its own capsules' distance;
// the collision weight that separates those (100 and more, against the rig solve's contact
// weight 3000) presses short rig segments elsewhere in the take (Rigify's 47 mm Spine1, 35 % off
// its length on 18_05), and Lv1's few iterations a window are not enough at the engine's 5.
//
// The excess of a frame is max over the capsule pairs of different characters of s - |c1 - c2|
// (metres; s of capsule_term.h, the closest points of the segments). Frames above kExcessM,
// widened by kMarginFrames either side (the motion eases in and out of the correction), make
// runs; each run is one spacetime problem: its frames free, two frames either side fixed
// context (the acceleration term reads them), every term as in Lv1, the collision weight
// Weights::separation, Settings::separationIterations local-global iterations (capsules join on
// the first: the run starts from the solved motion). A run keeps its result only where it lowers
// the run's deepest excess; up to kRounds rounds, each over the runs still overlapping after the
// last. Off (the engine's default) with separationIterations 0; the rig
// solves' defaults (core/rig/solve-defaults.js) switch it on.
#pragma once

#include "solver/retarget.h"

namespace duet {

// Per frame, the deepest excess over the capsule term's allowance of pairs of different
// characters in positions (metres, 0: none).
std::vector<double> separationExcess(const SolveContext& ctx, const double* positions);

// The runs of frames [f0, f1] a round solves: frames above kExcessM widened by kMarginFrames.
std::vector<std::pair<int, int>> separationRuns(const std::vector<double>& excess);

// Re-solves res.positions (and control->live) where the excess stays; fills res.separationRuns
// (runs kept, over the rounds) and separationMs. Returns false when cancelled.
bool separateOverlaps(const SolveContext& ctx, RetargetResult& res, const ProgressFn& progress, const CancelFn& cancel,
                      RunControl* control);

}  // namespace duet

// The solver weights a retarget onto users' rigs starts from, over the solver's own defaults
// (wasm/src/solver/types.h); a user's --weight (or the editor's field) still wins.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// contact 3000 (solver default 60): a rig's proportions no longer scale the contacts' target
// distances (Targets::contactScale), and the close pairs of some takes are 20-25 cm apart in the
// capture, where the contact falloff (1 - d / 25 cm)^2 leaves 0-4 % of the weight. Tuned on CMU
// 18_01 and 22_07 (bench/rigs.mjs, 30 / 60 / 300 / 1000 / 3000: 18_01's contact error 102 / 96 /
// 59 / 23 / 14 mm against the naive copy's 45.6); figures on all takes in core/rig/README.md.
export const RIG_WEIGHTS = Object.freeze({ contact: 3000 });

/** The weights of a solve: the rig defaults when any character has a target rig, then the user's. */
export function solveWeights(userWeights, hasRigs) {
  return { ...(hasRigs ? RIG_WEIGHTS : {}), ...userWeights };
}

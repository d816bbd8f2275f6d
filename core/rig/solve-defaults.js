// The solver weights a retarget onto users' rigs starts from, over the solver's own defaults
// (wasm/src/solver/types.h), where a rig asks for other proportions than the capture's (some
// bone's lengthScale not 1: the capture's own skeleton as the rig solves as today's scaled copy);
// a user's --weight (or a weight the user changed in the editor) still wins. solveSettings is
// the one place they are applied: the CLI (bin/commands/retarget.js) and the editor's session
// (core/solver/retarget-session.js) both call it on the solver input they send the scene of.
// SPDX-License-Identifier: GPL-3.0-or-later
//
// Tuned on CMU 18_01 and 22_07, figures on all five takes in core/rig/README.md (bench/rigs.mjs):
// contact 3000 (solver default 60): a rig's proportions no longer scale the contacts' target
//   distances (Targets::contactScale), and the close pairs of some takes are 20-25 cm apart in the
//   capture, where the falloff (1 - d / 25 cm)^2 leaves 0-4 % of the weight; 30 / 60 / 300 / 1000
//   / 3000 gave 18_01 102 / 96 / 59 / 23 / 14 mm against the naive copy's 45.6.
// acceleration 0.2 (the paper's; solver default 15): the term holds the acceleration of the
//   displacement from the naive retarget, the capture scaled bone by bone, which is not the rig's
//   shape: at 15 it fights the rig shape term (18_01 mapped bones max 2.2 / 1.0 %, planted feet
//   4.1 mm max; at 2: 1.6 / 0.5 %, 2.0 mm; at 0.2: 0.8 / 0.3 %, 0.8 mm).
// Tuned on CMU 18_05, 22_12 and 22_17 (the takes whose overlap was over the capture's own),
// checked on 18_01 and 22_07 (branch rigover, figures in core/rig/README.md):
// collision 100 (solver default 5) and lv1 10 (default 5): against contact 3000 the capsules lost
//   (a pair crossing by 76 mm on 22_17), and Lv1's few iterations left the pairs that join late
//   overlapped; deepest overlap 18_05 / 22_12 / 22_17 at collision 5: 9.9 / 11.0 / 76.2 mm, 50:
//   6.0 / 8.4 / 25.7, 50 with lv1 10: 6.0 / 6.6 / 13.9, 100 with lv1 10: 3.2 / 8.0 / 10.1 (the
//   capture's own 3.6 / 0 / 0); collision 250 put planted feet at 1.0-1.2 mm (over the 1 mm bar).
import { SETTINGS } from '../solver/settings-schema.js';

export const RIG_WEIGHTS = Object.freeze({ contact: 3000, acceleration: 0.2, collision: 100 });
// the solver settings (not weights) a rig solve starts from, as the weights: a value the user set wins
export const RIG_ITERATIONS = Object.freeze({ lv1: 10 });

const EPS = 1e-6;

/** Whether the solver input's bones take other proportions than the capture's (a user's rig). */
export function hasOwnProportions(bones) {
  return bones.some((b) => Math.abs((b.lengthScale ?? 1) - 1) > EPS);
}

/** The weights of a solve over the solver input's bones: the rig defaults where a rig changes a length, then the user's. */
export function solveWeights(userWeights, bones) {
  return { ...(hasOwnProportions(bones) ? RIG_WEIGHTS : {}), ...userWeights };
}

const SCHEMA_WEIGHTS = Object.fromEntries(
  SETTINGS.filter((s) => s.key.startsWith('w.')).map((s) => [s.key.slice(2), s.default]),
);
const SCHEMA_DEFAULT = Object.fromEntries(SETTINGS.map((s) => [s.key, s.default]));

/**
 * The iteration settings of a solve over the solver input's bones: the rig's (RIG_ITERATIONS) where
 * a rig changes a length and the setting is absent or at its schema default (untouched), else the
 * settings' own.
 */
export function solveIterations(settings, bones) {
  if (!hasOwnProportions(bones)) return {};
  return Object.fromEntries(
    Object.entries(RIG_ITERATIONS).filter(([k]) => settings[k] === undefined || settings[k] === SCHEMA_DEFAULT[k]),
  );
}

/**
 * The weights a user set, of a set holding every weight (the editor's document: untouched ones
 * at their default): those that differ from the schema's (the engine's) defaults. A weight typed
 * back to its plain default reads as untouched, so on a rig scene it takes the rig's.
 */
export function userWeights(weights = {}) {
  return Object.fromEntries(Object.entries(weights).filter(([k, v]) => v !== SCHEMA_WEIGHTS[k]));
}

/**
 * solveSettings(settings, input) -> the settings object the engine gets for this solver input:
 * its weights the rig defaults (where the input's rigs change lengths) under the user's, and
 * the rig's Lv1 iterations where the user left them at the default.
 */
export function solveSettings(settings, input) {
  return {
    ...settings,
    ...solveIterations(settings, input.bones),
    weights: solveWeights(settings.weights ?? {}, input.bones),
  };
}

/**
 * What the editor's weight fields show for a document's weights (every weight, untouched ones at
 * the schema's default) on a solver input's bones: the weights the solve gets (the user's, else
 * the rig's, else the default) and the keys that are the rig's defaults (for the fields' hint).
 */
export function shownWeights(weights, bones = []) {
  const user = userWeights(weights);
  const rig = hasOwnProportions(bones) ? RIG_WEIGHTS : {};
  return {
    values: { ...weights, ...rig, ...user },
    fromRig: new Set(Object.keys(rig).filter((k) => !(k in user))),
  };
}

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
// Tuned on CMU 18_05, 22_12 and 22_17 (overlap over the capture's own) and 18_05, 22_07 (Rigify's
// bones in the solve), figures on all five takes in core/rig/README.md (branch rigover):
// lv1 10 (solver default 5), collision at the solver's 5: with contacts that give way and capsules
//   that join on Lv1's first iteration, collision 100 (lv1 10) brought the deepest overlap 18_05 /
//   22_12 / 22_17 to 3.2 / 8.0 / 10.1 mm (the capture's own 3.6 / 0 / 0) but pressed Rigify's short
//   Spine1 segment to 35 % off its length in the solve, the rig's joints 40 mm from the solved
//   vertices (18_05, 22_07); collision 25: 7.8 / 7.4 / 21.3 mm, Rigify 13.3 %, 30.6 mm (18_05);
//   collision 5: 9.9 / 8.6 / 50.3 mm (before those, at lv1 5: 51.2 / 15.6 / 80.7),
//   solve mapped bones within 3.9 %, rig vs solve within 6.6 mm on all five takes.
// Tuned on CMU 18_05, 22_12 and 22_17 (18_01, 22_07 held out), branch overlap:
// separationIterations 30 (engine default 0: off) at w.separation 1000: MR's separation pass
//   (wasm/src/solver/separation.h) re-solves only the frames still overlapping after Lv1, with the
//   pairs of different characters at 1000, so the rest of the take keeps collision 5. Overlap
//   18_05 / 22_12 / 22_17 10.0 / 8.6 / 50.2 -> 2.7 / 0.5 / 0.5 mm (the capture's own 3.6 / 0 / 0);
//   10 iterations at 100: 2.9 / 4.4 / 4.8 with every pair raised, which pressed Rigify's Spine1 to
//   35 % off in the solve (pairs within a body raised too: now only those of different characters);
//   those pairs raised at 100: 8.2 / 1.7 / 4.8; 1000 and 30: 2.6 / 0.6 / 3.1 until the pass's
//   closest points followed within 0.5 mm (Lv1's 5 mm slack left 2-3 mm on 22_17's fingers).
import { SETTINGS } from '../solver/settings-schema.js';

export const RIG_WEIGHTS = Object.freeze({ contact: 3000, acceleration: 0.2 });
// the solver settings (not weights) a rig solve starts from, as the weights: a value the user set wins
export const RIG_ITERATIONS = Object.freeze({ lv1: 10, separationIterations: 30 });

const EPS = 1e-6;

/** Whether the solver input's bones take other proportions than the capture's (a user's rig). */
export function hasOwnProportions(bones) {
  return bones.some((b) => Math.abs((b.lengthScale ?? 1) - 1) > EPS);
}

/**
 * The weights of a solve over the solver input's bones: the rig defaults where a rig changes a
 * length, then the user's.
 */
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

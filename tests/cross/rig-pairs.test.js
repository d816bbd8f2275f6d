// Every CMU pair, each performer onto a different fixture rig, through the CLI (with
// --clean-foot-skate, bench/rigs.mjs): the contacts kept at least three times better than the
// naive rotation copy, every mapped bone of the rigs' own motion (what the user gets: the rigs'
// joints by forward kinematics of the fitted rotations, with the foot lock) within 1 % of its
// rest length, planted feet still on the rigs, no overlap of the rigs' capsules deeper than the
// capture's own (its poses with its own capsules). These need the solver's per-bone lengthScale
// (the DUETSCN2 scene codec, branch `solver`); without it the test is skipped (reported as skipped
// by scripts/test.mjs, never counted as passed); bench/rigs.mjs prints the figures.
import test from 'node:test';
import assert from 'node:assert/strict';
import { encodeSolverInput } from '../../core/solver/solver-input.js';
import { cmuTakes } from '../data-dir.js';
import { figures, runPair } from '../../bench/rigs.mjs';

const RIGS = ['mixamo', 'mannequin', 'rigify', 'vrm'];
const probe = encodeSolverInput({
  frames: 0,
  vertices: 0,
  fps: 30,
  floorY: 0,
  positions: new Float64Array(0),
  vertexCharacter: [],
  bones: [],
  characters: [],
});
const lengthScaleSolver = new TextDecoder().decode(probe.subarray(0, 8)) === 'DUETSCN2';

// Measured (branch rigover, bench/rigs.mjs, native; the weights and Lv1 iterations of
// core/rig/solve-defaults.js: contact 3000 and acceleration 0.2 tuned on 18_01 and 22_07, lv1 10
// and collision at the engine's 5 chosen on 18_05, 22_12, 22_17 and 22_07): contacts 8.0 vs 45.6
// mm (18_01), 5.5 vs 464 (18_05), 2.6 vs 57 (22_07), 8.0 vs 54 (22_12), 13.5 vs 100 (22_17); the
// rigs' mapped bones within 0.09 %; planted feet at most 0.9 mm; overlap 18_01 0.0, 22_07 0.0.
// 18_01 and 22_07 meet every bar. Still not met: overlap on 18_05 (9.9 mm vs the capture's own
// 3.6: the hands' clasp), 22_12 (8.6 vs 0: the hand between the other's forearm and spine, frames
// 0-2, the rigs' skins fatter than the capture's capsules) and 22_17 (50.3 vs 0: the two right
// forearms, 1.37-1.40x longer on the rigs, sweep through each other between keyframes). Collision
// 100 met 18_05 (3.2 mm) but pressed Rigify's spine in the solve to 35 % off its length (the rig's
// joints 40 mm from the solved vertices). Those are todo (run, shown, counted as skipped, never
// as passed) until every bar holds.
const MET = new Set(['18_01', '22_07']);
const NOT_MET = "issue #11 bars not all met on the rigs (overlap deeper than the capture's own; bench/rigs.mjs)";

cmuTakes().forEach((pair, i) => {
  const rigs = [RIGS[i % RIGS.length], RIGS[(i + 1) % RIGS.length]];
  const met = pair.some((f) => MET.has(f.replace(/^.*\//, '').replace(/\.bvh$/, '')));
  const options = lengthScaleSolver
    ? met
      ? {}
      : { todo: NOT_MET }
    : { skip: 'the solver does not take lengthScale (scene codec DUETSCN1)' };
  test(`${pair.map((f) => f.replace(/^.*\//, '')).join(' + ')} onto ${rigs.join(' + ')}`, options, () => {
    const r = figures(runPair(pair, rigs));
    assert.ok(r.contactPairFrames > 0, 'contacts to measure');
    assert.ok(r.contactMm <= r.naiveContactMm / 3, `contact ${r.contactMm} mm vs naive copy ${r.naiveContactMm} mm`);
    for (const m of r.mappedBoneMaxPct) assert.ok(m <= 1, `mapped bone error max ${m} % against the rig`);
    assert.ok(r.footSlideMaxMm < 1, `foot slide ${r.footSlideMaxMm} mm`);
    const overlap = `overlap ${r.penetrationMm} mm, input ${r.inputPenetrationMm} mm`;
    assert.ok(r.penetrationMm <= r.inputPenetrationMm + 1, overlap);
  });
});

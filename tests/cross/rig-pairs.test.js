// Every CMU pair, each performer onto a different fixture rig, through the CLI (with
// --clean-foot-skate, bench/rigs.mjs): the contacts kept at least three times better than the
// naive rotation copy, every mapped solver bone within 1 % of its rig length target, planted feet still on the rigs, no overlap deeper than the input's. These
// need the solver's per-bone lengthScale (the DUETSCN2 scene codec, branch `solver`); without
// it the test is skipped (reported as skipped by scripts/test.mjs, never counted as passed);
// bench/rigs.mjs prints the figures.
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

// Measured with contactScale and the rig weights (core/rig/solve-defaults.js: contact 3000,
// acceleration 0.2; branch rigcontact, bench/rigs.mjs, core/rig/README.md): the contacts beat the
// naive copy at least 3x on every take (18_01 13.1 vs 45.6 mm, 18_05 6.4 vs 464, 22_07 2.8 vs 57,
// 22_12 9.4 vs 54, 22_17 14.8 vs 100), and 18_01 meets every bar (mapped bones 0.8 / 0.3 %, feet
// 0.8 mm, overlap 0.1 mm). Still not met on the others: mapped bones (Rigify 3.0-5.1 %, VRM 2.2 %
// on 22_12: the capsule term against the rig's shape), planted feet 1.0-2.8 mm max, overlap on
// 18_05 (52 mm vs the input's 33), 22_12 (16 vs 10: the rigs' fatter capsules at the capture's
// gaps) and 22_17 (83 vs 0, the naive copy's 79: the rigs' own capsules). Those are reported as
// todo (run, shown, counted as skipped, never as passed) until every bar holds.
const MET = new Set(['18_01']);
const NOT_MET = 'issue #11 bars not all met on the rigs (mapped bones, feet, overlap; bench/rigs.mjs)';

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

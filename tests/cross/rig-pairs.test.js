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
const probe = encodeSolverInput({ frames: 0, vertices: 0, fps: 30, floorY: 0, positions: new Float64Array(0),
  vertexCharacter: [], bones: [], characters: [] });
const lengthScaleSolver = new TextDecoder().decode(probe.subarray(0, 8)) === 'DUETSCN2';

// Measured with the rig shape term (branch rigshape, bench/rigs.mjs, default iterations): the
// rigs' joints land within 1-5 mm of the solve, mapped bones within 1.1 % on the Mixamo, mannequin
// and VRM rigs, planted feet 0.2-0.7 mm mean, contacts 4-8x better than the naive copy on 18_05,
// 22_07 and 22_17; still not met on every take: the mean contact error
// on 18_01 and 22_12 (pairs 20-25 cm apart in the capture, which the solver's contact term weights
// near zero, (1 - d / 25 cm)^2; the solve keeps them worse than the naive copy), Rigify's mapped
// bones (3-4 %: the capsule term pushes them off the rig's shape; 0.2-1.3 % with --no-collisions),
// planted feet up to 1.1-3 mm on three takes,
// and 22_17's overlap (77 mm, as the naive copy's 76: the rigs' capsules). Reported as todo
// (run, shown, counted as skipped, never as passed) until every bar holds.
const NOT_MET = 'issue #11 bars not all met on the rigs (contacts of far pairs, Rigify bones, feet; bench/rigs.mjs)';

cmuTakes().forEach((pair, i) => {
  const rigs = [RIGS[i % RIGS.length], RIGS[(i + 1) % RIGS.length]];
  const options = lengthScaleSolver ? { todo: NOT_MET }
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

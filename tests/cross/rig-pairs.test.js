// Every CMU pair, each performer onto a different fixture rig, through the CLI: the contacts kept
// at least three times better than the naive rotation copy, every solver bone within 1 % of its
// rig length target, planted feet still on the rigs, no overlap deeper than the input's. These
// need the solver's per-bone lengthScale (the DUETSCN2 scene codec, branch `solver`): before
// it is merged the solver aims at the capture's own lengths and the test is skipped (reported
// as skipped by scripts/test.mjs, never counted as passed); bench/rigs.mjs prints the figures.
import test from 'node:test';
import assert from 'node:assert/strict';
import { encodeSolverInput } from '../../core/solver/solver-input.js';
import { cmuTakes } from '../data-dir.js';
import { figures, runPair } from '../../bench/rigs.mjs';

const RIGS = ['mixamo', 'mannequin', 'rigify', 'vrm'];
const probe = encodeSolverInput({ frames: 0, vertices: 0, fps: 30, floorY: 0, positions: new Float64Array(0),
  vertexCharacter: [], bones: [], characters: [] });
const lengthScaleSolver = new TextDecoder().decode(probe.subarray(0, 8)) === 'DUETSCN2';

cmuTakes().forEach((pair, i) => {
  const rigs = [RIGS[i % RIGS.length], RIGS[(i + 1) % RIGS.length]];
  test(`${pair.map((f) => f.replace(/^.*\//, '')).join(' + ')} onto ${rigs.join(' + ')}`,
    { skip: lengthScaleSolver ? false : 'the solver does not take lengthScale yet (scene codec DUETSCN1)' }, () => {
      const r = figures(runPair(pair, rigs));
      assert.ok(r.contactPairFrames > 0, 'contacts to measure');
      assert.ok(r.contactMm <= r.naiveContactMm / 3, `contact ${r.contactMm} mm vs naive copy ${r.naiveContactMm} mm`);
      for (const m of r.boneMaxPct) assert.ok(m <= 1, `bone error max ${m} % against the rig`);
      assert.ok(r.footSlideMaxMm < 1, `foot slide ${r.footSlideMaxMm} mm`);
      const overlap = `overlap ${r.penetrationMm} mm, input ${r.inputPenetrationMm} mm`;
      assert.ok(r.penetrationMm <= r.inputPenetrationMm + 1, overlap);
    });
});

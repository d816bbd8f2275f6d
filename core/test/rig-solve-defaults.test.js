// The rig weights start a solve only where a rig changes a length: the capture's own skeleton as
// the rig keeps the solver's defaults (the identity bar), and a user's weight always wins.
import test from 'node:test';
import assert from 'node:assert/strict';
import { RIG_ITERATIONS, RIG_WEIGHTS, shownWeights, solveSettings, solveWeights } from '../rig/solve-defaults.js';
import { SETTINGS } from '../solver/settings-schema.js';

const bones = (...scales) => scales.map((lengthScale) => ({ lengthScale }));

test("a rig of the capture's own proportions keeps the solver's default weights", () => {
  assert.deepEqual(solveWeights({}, bones(1, 1, 1)), {});
  assert.deepEqual(solveWeights({ bone: 8 }, [{}, {}]), { bone: 8 });
});

test("a rig of other proportions starts from the rig weights; the user's override them", () => {
  assert.deepEqual(solveWeights({}, bones(1, 1.42, 1)), { ...RIG_WEIGHTS });
  const w = solveWeights({ contact: 60 }, bones(0.9));
  assert.equal(w.contact, 60);
  assert.equal(w.acceleration, RIG_WEIGHTS.acceleration);
});

test("the editor's fields show the weights a rig scene's solve gets, and which are the rig's", () => {
  const defaults = Object.fromEntries(
    SETTINGS.filter((s) => s.key.startsWith('w.')).map((s) => [s.key.slice(2), s.default]),
  );
  const rig = shownWeights(defaults, bones(1, 1.42));
  assert.deepEqual(rig.values, { ...defaults, ...RIG_WEIGHTS });
  assert.deepEqual([...rig.fromRig].sort(), Object.keys(RIG_WEIGHTS).sort());
  const changed = shownWeights({ ...defaults, contact: 700 }, bones(1.42));
  assert.equal(changed.values.contact, 700);
  assert.ok(!changed.fromRig.has('contact'));
  const own = shownWeights(defaults, bones(1, 1));
  assert.deepEqual(own.values, defaults);
  assert.equal(own.fromRig.size, 0);
});

test("a rig of other proportions takes the rig's Lv1 iterations unless the user set them", () => {
  const rigInput = { bones: bones(1, 1.42) };
  assert.equal(solveSettings({ lv1: 5 }, rigInput).lv1, RIG_ITERATIONS.lv1);
  assert.equal(solveSettings({}, rigInput).lv1, RIG_ITERATIONS.lv1);
  assert.equal(solveSettings({ lv1: 7 }, rigInput).lv1, 7);
  assert.equal(solveSettings({ lv1: 5 }, { bones: bones(1, 1) }).lv1, 5);
  // collision is not a rig default: the engine's own (solve-defaults.js)
  assert.equal(solveSettings({ lv1: 5 }, rigInput).weights.collision, undefined);
  assert.equal(solveSettings({ lv1: 5, weights: { collision: 100 } }, rigInput).weights.collision, 100);
});

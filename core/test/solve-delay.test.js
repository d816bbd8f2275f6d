// The editor's wait before a re-solve (core/editor/solve-delay.js): a posture edit's release
// solves at once, every other change (a slider's stream) after the debounce.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { SETTINGS_DEBOUNCE_MS, postureEditOnly, solveDelay } from '../editor/solve-delay.js';

const edit = (target, more = {}) => ({ vertex: 3, frame: 40, target, fadeIn: 10, fadeOut: 10, weight: 0, ...more });
const settings = (edits, more = {}) => ({ method: 'mr', lv0: 10, lv1: 5, scale: [1.1, 0.9], edits, ...more });

test('a moved target, a new edit or a deleted one solves at once', () => {
  const before = settings([edit([0, 1, 0])]);
  assert.equal(solveDelay(before, settings([edit([0.1, 1, 0])])), 0);
  assert.equal(solveDelay(before, settings([edit([0, 1, 0]), edit([1, 1, 1], { vertex: 5 })])), 0);
  assert.equal(solveDelay(before, settings([])), 0);
  assert.equal(solveDelay(settings([]), settings([edit([0, 1, 0])])), 0);
});

test('a fade or weight slider, any other setting, or no change at all waits for the debounce', () => {
  const before = settings([edit([0, 1, 0])]);
  assert.equal(solveDelay(before, settings([edit([0, 1, 0], { fadeIn: 12 })])), SETTINGS_DEBOUNCE_MS);
  assert.equal(solveDelay(before, settings([edit([0, 1, 0], { weight: 2 })])), SETTINGS_DEBOUNCE_MS);
  assert.equal(solveDelay(before, settings([edit([0.1, 1, 0])], { scale: [1.2, 0.9] })), SETTINGS_DEBOUNCE_MS);
  assert.equal(postureEditOnly(before, settings([edit([0, 1, 0])])), false);
  assert.equal(solveDelay(null, before), SETTINGS_DEBOUNCE_MS);
});

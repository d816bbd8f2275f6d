// The editor document's starting scales: the demo's (DEMO_SCALES) when asked for, else 1;
// out-of-range or missing values are clamped or fall back to 1.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { initialDocument } from '../editor/document.js';
import { DEMO_SCALES } from '../demo/demo-defaults.js';

const scene = {
  characters: [
    { name: 'A', unitMeters: 0.01 },
    { name: 'B', unitMeters: 0.01 },
  ],
};

test('a scene opens at scale 1 unless scales are given', () => {
  assert.deepEqual(
    initialDocument(scene).characters.map((c) => c.scale),
    [1, 1],
  );
  assert.deepEqual(
    initialDocument(scene, 3, { scales: DEMO_SCALES }).characters.map((c) => c.scale),
    DEMO_SCALES,
  );
  assert.notDeepEqual(DEMO_SCALES, [1, 1], 'the demo opens retargeted');
});

test("starting scales are clamped to the sliders' range; a missing one is 1", () => {
  assert.deepEqual(
    initialDocument(scene, 0, { scales: [9, 'x'] }).characters.map((c) => c.scale),
    [1.5, 1],
  );
  assert.deepEqual(
    initialDocument(scene, 0, { scales: [0.1] }).characters.map((c) => c.scale),
    [0.5, 1],
  );
});

test("the clean-foot-skate toggle is off by default and reaches the solver's settings text", async () => {
  const { editorReducer, solverSettings } = await import('../editor/document.js');
  const { settingsText } = await import('../solver/solver-input.js');
  const doc = initialDocument(scene);
  assert.equal(solverSettings(doc).cleanFootSkate, false);
  assert.match(settingsText(solverSettings(doc)), /^cleanFootSkate=0$/m);
  const on = editorReducer(doc, { type: 'settings', patch: { cleanFootSkate: true } });
  assert.match(settingsText(solverSettings(on)), /^cleanFootSkate=1$/m);
});

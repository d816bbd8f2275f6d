// Pinned contacts in the editor document (core/editor/document.js pins): added, changed and removed by
// the reducer, handed to the solver as vertex pairs over ordered frames (settingsText writes each as
// a `pin=` line the engine parses), and rebuilt from a share, which drops malformed ones.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { documentFromShare, editorReducer, initialDocument, solverSettings } from '../editor/document.js';
import { settingsText } from '../solver/solver-input.js';
import { EDIT_FADE_FRAMES } from '../solver/settings-schema.js';

const scene = {
  characters: [
    { name: 'A', unitMeters: 0.01 },
    { name: 'B', unitMeters: 0.01 },
  ],
};
const hand = { character: 0, joint: 7, vertex: 5 },
  shoulder = { character: 1, joint: 4, vertex: 30 };

test('a pin is added, changed and removed; the solver gets its vertices and ordered frames', () => {
  let doc = initialDocument(scene);
  assert.deepEqual(doc.pins, []);
  doc = editorReducer(doc, { type: 'addPin', pin: { id: 3, a: hand, b: shoulder, from: 40, to: 70 } });
  assert.equal(doc.pins[0].fadeIn, EDIT_FADE_FRAMES);
  doc = editorReducer(doc, { type: 'updatePin', id: 3, patch: { from: 90 } });
  const [pin] = solverSettings(doc).pins;
  assert.deepEqual(pin, { a: 5, b: 30, from: 70, to: 90, fadeIn: EDIT_FADE_FRAMES, fadeOut: EDIT_FADE_FRAMES });
  assert.match(settingsText(solverSettings(doc)), /^pin=5,30,70,90,10,10,0,0$/m);
  assert.deepEqual(editorReducer(doc, { type: 'removePin', id: 3 }).pins, []);
  assert.deepEqual(editorReducer(doc, { type: 'removePin', id: 4 }).pins, doc.pins, 'another id: kept');
});

test('a share rebuilds its pins; malformed ones are dropped, missing fades take the default', () => {
  const good = { id: 9, a: hand, b: shoulder, from: 10, to: 20, fadeIn: 3, fadeOut: 4 };
  const doc = documentFromShare(scene, {
    pins: [
      good,
      { a: hand, b: hand, from: 1, to: 2 }, // one joint twice
      { a: hand, b: { character: 1 }, from: 1, to: 2 }, // no vertex
      { a: hand, b: shoulder, from: 'x', to: 2 },
      { a: hand, b: shoulder, from: 30, to: 25 },
      null,
    ],
  });
  assert.deepEqual(doc.pins, [
    good,
    { id: 2, a: hand, b: shoulder, from: 25, to: 30, fadeIn: EDIT_FADE_FRAMES, fadeOut: EDIT_FADE_FRAMES },
  ]);
  assert.deepEqual(documentFromShare(scene, {}).pins, [], 'an old share has none');
});

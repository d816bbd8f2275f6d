// The editor document holds the joint-mapping entries changed by hand (issue #11), so they are
// undo steps like any other change: mapJoint per entry, per rig; resetMapping; another rig's
// entry starts afresh. Run: node --test core/test/document-mapping.test.js
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { editorReducer, initialDocument } from '../editor/document.js';

const scene = {
  characters: [
    { name: 'A', unitMeters: 1 },
    { name: 'B', unitMeters: 1 },
  ],
};

test('mapJoint records entries per character and rig; resetMapping clears them; nothing else moves', () => {
  const d0 = initialDocument(scene);
  assert.deepEqual(d0.mappings, [null, null]);
  const d1 = editorReducer(d0, { type: 'mapJoint', character: 1, rig: 'rig1', joint: 'lowerarm_l', source: null });
  const d2 = editorReducer(d1, { type: 'mapJoint', character: 1, rig: 'rig1', joint: 'hand_l', source: 'LeftHand' });
  assert.deepEqual(d2.mappings, [null, { rig: 'rig1', joints: { lowerarm_l: null, hand_l: 'LeftHand' } }]);
  assert.equal(d2.characters, d0.characters, 'the geometry is untouched');
  assert.deepEqual(d1.mappings[1].joints, { lowerarm_l: null }, 'immutable: d1 as it was');
  const other = editorReducer(d2, { type: 'mapJoint', character: 1, rig: 'rig2', joint: 'pelvis', source: 'Hips' });
  assert.deepEqual(other.mappings[1], { rig: 'rig2', joints: { pelvis: 'Hips' } }, 'a new rig starts afresh');
  assert.deepEqual(editorReducer(d2, { type: 'resetMapping', character: 1 }).mappings, [null, null]);
});

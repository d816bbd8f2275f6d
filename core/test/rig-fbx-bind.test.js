// An FBX whose rest pose (the bones' Lcl transforms) is not its bind pose (the skin clusters'
// TransformLink): made from rigify.fbx as ASCII (scripts/fbx-to-ascii.mjs) with DEF-hand.L's
// Lcl Translation lengthened by 5 cm along the bone. The reader must say so and show the skin
// as three would draw it in the rest pose: the hand's vertices 5 cm further out.
//   node --test core/test/rig-fbx-bind.test.js

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { readRig } from '../rig/read-rig.js';
import { fbxToAscii } from '../../scripts/fbx-to-ascii.mjs';

const FILE = fileURLToPath(new URL('../../tests/fixtures/rigs/rigify.fbx', import.meta.url));

test("rigify.fbx with the hand moved off its bind pose: a warning, and the hand's skin follows the bone", async () => {
  const bytes = new Uint8Array(readFileSync(FILE));
  const lines = fbxToAscii(bytes).split('\n');
  const model = lines.findIndex((l) => l.includes('"Model::DEF-hand.L", "LimbNode"'));
  const at = lines.findIndex((l, i) => i > model && l.includes('P: "Lcl Translation"'));
  const fields = lines[at].split(',');
  fields[5] = String(Number(fields[5]) + 0.05); // the bone's own +Y: along the forearm
  lines[at] = fields.join(',');
  const moved = await readRig(new TextEncoder().encode(lines.join('\n')), { file: 'moved.fbx' });
  const original = await readRig(bytes, { file: 'rigify.fbx' });
  assert.equal(moved.warnings.length, 1);
  const expected = /^rigify_body was bound in another pose than the rest pose \(up to 50\.0 mm, 0\.0 degrees\)/;
  assert.match(moved.warnings[0], expected);
  const hand = moved.joints.findIndex((j) => j.name === 'DEF-hand.L');
  const [p, q] = [moved.joints[hand].restWorld.position, original.joints[hand].restWorld.position];
  const shift = [0, 1, 2].map((a) => p[a] - q[a]);
  assert.ok(Math.abs(Math.hypot(...shift) - 0.05) < 1e-5, 'the hand joint moved 5 cm');
  let checked = 0;
  for (let v = 0; v < moved.mesh.positions.length / 3; v++) {
    if (!(moved.mesh.skinIndex[4 * v] === hand && moved.mesh.skinWeight[4 * v] === 1)) continue;
    for (let a = 0; a < 3; a++) {
      assert.ok(Math.abs(moved.mesh.positions[3 * v + a] - original.mesh.positions[3 * v + a] - shift[a]) < 1e-5);
    }
    checked++;
  }
  assert.ok(checked >= 16, `${checked} hand vertices moved with the hand`);
});

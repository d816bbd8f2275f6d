// The scene codec, declared once (core/solver/scene-codec.js SCENE_LAYOUT): the JS encoder
// (encodeSolverInput), the engine's C++ decoder and encoder (duet-native scene: decodeScene then
// encodeScene) and the layout's own reader agree, on a real two-character scene with a rig's
// length scales (bones with lengthScale != 1) and both characters' feet.
import test from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { cmuTakes } from '../data-dir.js';
import { NATIVE_ENGINE, loadScene } from '../../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput } from '../../core/solver/solver-input.js';
import { SCENE_LAYOUT, SCENE_MAGIC, readScene } from '../../core/solver/scene-codec.js';

const [A, B] = cmuTakes()[0];

async function smallInput() {
  const full = buildSolverInput(await loadScene([A, B]), { fps: 30 });
  const input = { ...full, frames: 5, positions: full.positions.slice(0, 5 * full.vertices * 3) };
  // a rig's length targets: every third bone 1.25 (the codec carries what it is given)
  input.bones = input.bones.map((b, i) => ({ ...b, lengthScale: i % 3 === 0 ? 1.25 : 1 }));
  return input;
}

test('the layout reader reads what the JS encoder writes, field by field', async () => {
  const input = await smallInput();
  const bytes = encodeSolverInput(input);
  assert.equal(new TextDecoder().decode(bytes.subarray(0, 8)), SCENE_MAGIC);
  const s = readScene(bytes);
  assert.deepEqual(
    [s.frames, s.vertices, s.characterCount, s.boneCount, s.fps, s.floorY],
    [input.frames, input.vertices, input.characters.length, input.bones.length, input.fps, input.floorY],
  );
  assert.deepEqual(Array.from(s.positions), Array.from(input.positions));
  assert.deepEqual(Array.from(s.vertexCharacter), Array.from(input.vertexCharacter));
  const boneFields = SCENE_LAYOUT.find((f) => f.name === 'bones').record.map((f) => f.name);
  s.bones.forEach((b, i) => {
    for (const k of boneFields) assert.equal(b[k], input.bones[i][k], `bone ${i} ${k}`);
  });
  assert.ok(s.bones.some((b) => b.lengthScale === 1.25));
  s.characters.forEach((c, i) => {
    assert.equal(c.root, input.characters[i].root);
    assert.deepEqual(
      c.feet,
      input.characters[i].feet.map(({ ankle, toe }) => ({ ankle, toe })),
    );
  });
  assert.ok(
    s.characters.every((c) => c.footCount === 2),
    'both characters have two feet',
  );
});

test('the C++ codec decodes and re-encodes the JS bytes unchanged', async () => {
  assert.ok(fs.existsSync(NATIVE_ENGINE), `${NATIVE_ENGINE} is built (node scripts/build.mjs)`);
  const bytes = encodeSolverInput(await smallInput());
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-codec-'));
  try {
    const inFile = path.join(dir, 'in.bin'),
      outFile = path.join(dir, 'out.bin');
    fs.writeFileSync(inFile, bytes);
    const r = spawnSync(NATIVE_ENGINE, ['scene', inFile, outFile], { encoding: 'utf8' });
    assert.equal(r.status, 0, r.stderr);
    const back = new Uint8Array(fs.readFileSync(outFile));
    assert.equal(back.length, bytes.length);
    assert.ok(Buffer.from(back).equals(Buffer.from(bytes)), 'C++ encodeScene(decodeScene(js)) == js');
    // a buffer one byte short is refused by both readers
    fs.writeFileSync(inFile, bytes.subarray(0, bytes.length - 1));
    const bad = spawnSync(NATIVE_ENGINE, ['scene', inFile, outFile], { encoding: 'utf8' });
    assert.equal(bad.status, 1);
    assert.match(bad.stderr, /ends early|trailing/);
    assert.throws(() => readScene(bytes.subarray(0, bytes.length - 1)), /ends early/);
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
});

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
import {
  SCENE_LAYOUT,
  SCENE_MAGIC,
  SCENE_SECTIONS,
  readScene,
  writeSceneSection,
} from '../../core/solver/scene-codec.js';
import { sceneSectionsInclude } from '../../scripts/scene-sections-cpp.mjs';

const [A, B] = cmuTakes()[0];

async function smallInput() {
  const full = buildSolverInput(await loadScene([A, B]), { fps: 30 });
  const input = { ...full, frames: 5, positions: full.positions.slice(0, 5 * full.vertices * 3) };
  // a rig's length targets: every third bone 1.25 (the codec carries what it is given)
  input.bones = input.bones.map((b, i) => ({ ...b, lengthScale: i % 3 === 0 ? 1.25 : 1 }));
  return input;
}

/** The engine's decodeScene then encodeScene on the bytes (duet-native scene): { status, stderr, bytes }. */
function cppRoundTrip(bytes) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-codec-'));
  try {
    const inFile = path.join(dir, 'in.bin'),
      outFile = path.join(dir, 'out.bin');
    fs.writeFileSync(inFile, bytes);
    const r = spawnSync(NATIVE_ENGINE, ['scene', inFile, outFile], { encoding: 'utf8' });
    return {
      status: r.status,
      stderr: r.stderr,
      bytes: r.status === 0 ? new Uint8Array(fs.readFileSync(outFile)) : null,
    };
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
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
  const r = cppRoundTrip(bytes);
  assert.equal(r.status, 0, r.stderr);
  assert.equal(r.bytes.length, bytes.length);
  assert.ok(Buffer.from(r.bytes).equals(Buffer.from(bytes)), 'C++ encodeScene(decodeScene(js)) == js');
  // a buffer one byte short is refused by both readers
  const bad = cppRoundTrip(bytes.subarray(0, bytes.length - 1));
  assert.equal(bad.status, 1);
  assert.match(bad.stderr, /ends early|trailing/);
  assert.throws(() => readScene(bytes.subarray(0, bytes.length - 1)), /ends early/);
});

// The optional sections (SCENE_SECTIONS): a rig's rigid shapes (RSHP), two props (PROP, one with a
// hull) and the capture's own capsule radii (CRAD) on the same scene. A field added, dropped or
// moved on one side only (the JS encoder, the layout, the C++ decoder or encoder) fails here: the
// bytes differ or the layout reads other values.
test('the optional sections RSHP, PROP and CRAD: the layout reads what both codecs write', async () => {
  assert.ok(fs.existsSync(NATIVE_ENGINE), `${NATIVE_ENGINE} is built (node scripts/build.mjs)`);
  const input = await smallInput();
  const V = input.vertices;
  input.shapeClusters = [
    {
      character: 0,
      root: 1,
      points: [
        { vertex: 2, segment: 1, offset: [0.125, -0.25, 0.5] },
        { vertex: 4, segment: 2, offset: [1.5, 2.25, -3] },
      ],
    },
    { character: 1, root: V - 1, points: [{ vertex: V - 2, segment: 0, offset: [0.01, 0.02, 0.03] }] },
  ];
  const pts = (from) => Array.from({ length: 8 }, (_, i) => from + i);
  input.props = [
    { character: 2, fixed: true, scaleWith: -1, points: pts(10) },
    { character: 3, fixed: false, scaleWith: 1, points: pts(V - 8), hull: [1, 0, 0, 0.75, 0, -1, 0.5, 0.25] },
  ];
  input.bones = input.bones.map((b, i) => ({ ...b, captureRadius: i === 1 ? b.radius * 0.5 : b.radius }));
  const bytes = encodeSolverInput(input);
  const s = readScene(bytes);
  const tags = SCENE_SECTIONS.map((x) => x.tag);
  assert.deepEqual(tags, ['RSHP', 'PROP', 'CRAD'], 'the sections the engine knows');
  assert.equal(s.shapeClusters.clusterCount, 2);
  s.shapeClusters.clusters.forEach((c, k) => {
    const want = input.shapeClusters[k];
    assert.deepEqual([c.character, c.root, c.pointCount], [want.character, want.root, want.points.length]);
    c.points.forEach((p, i) => {
      assert.deepEqual([p.vertex, p.segment], [want.points[i].vertex, want.points[i].segment]);
      assert.deepEqual(Array.from(p.offset), want.points[i].offset);
    });
  });
  assert.equal(s.props.propCount, 2);
  s.props.props.forEach((p, k) => {
    const want = input.props[k];
    assert.deepEqual(
      [p.character, p.fixed, p.scaleWith, p.pointCount],
      [want.character, want.fixed ? 1 : 0, want.scaleWith, 8],
    );
    assert.deepEqual(Array.from(p.points), want.points);
    assert.deepEqual(Array.from(p.planes), want.hull ?? []);
  });
  assert.equal(s.captureRadii.boneCount, input.bones.length);
  assert.deepEqual(
    Array.from(s.captureRadii.radii),
    input.bones.map((b) => b.captureRadius),
  );
  const r = cppRoundTrip(bytes);
  assert.equal(r.status, 0, r.stderr);
  assert.ok(Buffer.from(r.bytes).equals(Buffer.from(bytes)), 'C++ encodeScene(decodeScene(js)) == js, sections too');
  // the limits are the layout's: one point short of a prop's minimum is refused by name
  const min = SCENE_SECTIONS[1].fields[1].record.find((f) => f.name === 'pointCount').min;
  const bad = cppRoundTrip(encodeSolverInput({ ...input, props: [{ ...input.props[0], points: pts(0).slice(1) }] }));
  assert.equal(bad.status, 1);
  assert.match(bad.stderr, new RegExp(`scene section PROP: pointCount is ${min - 1}, not within ${min} to \\d+`));
});

// Both codecs of the optional sections come from SCENE_SECTIONS: the engine's from the text
// scripts/scene-sections-cpp.mjs generates (the build's copy is that text), the JS writer by walking it.
// Two fields of RSHP swapped in the declaration swap them on both sides.
test('the sections codec is the declaration: a change to it changes the C++ and the JS bytes alike', async () => {
  const generated = fs.readFileSync(path.join(path.dirname(NATIVE_ENGINE), 'generated/scene_sections.inc'), 'utf8');
  assert.ok(generated.endsWith(sceneSectionsInclude(SCENE_SECTIONS)), 'the build compiled the current declaration');
  const rshp = SCENE_SECTIONS[0],
    record = rshp.fields[1].record;
  const swapped = {
    ...rshp,
    fields: [rshp.fields[0], { ...rshp.fields[1], record: [record[1], record[0], ...record.slice(2)] }],
  };
  const before = sceneSectionsInclude([rshp]),
    after = sceneSectionsInclude([swapped]);
  const at = (text, s) => text.indexOf(s);
  assert.ok(at(before, 'e0.character = ') < at(before, 'e0.root = '), 'C++ reads character, then root');
  assert.ok(at(after, 'e0.root = ') < at(after, 'e0.character = '), 'the swapped declaration: root, then character');
  assert.ok(at(after, 'int32_t(e0.root)') < at(after, 'int32_t(e0.character)'), 'and writes them so');
  const input = { shapeClusters: [{ character: 1, root: 7, points: [{ vertex: 2, segment: 0, offset: [0, 0, 0] }] }] };
  const dv = (bytes) => new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const a = dv(writeSceneSection(rshp, input)),
    b = dv(writeSceneSection(swapped, input));
  assert.deepEqual([a.getInt32(12, true), a.getInt32(16, true)], [1, 7], 'JS writes character, then root');
  assert.deepEqual(
    [b.getInt32(12, true), b.getInt32(16, true)],
    [7, 1],
    'the swapped declaration: root, then character',
  );
});

// readRig on what is not a usable rig: the negative fixtures (tests/fixtures/rigs), a
// 300,000-vertex GLB made on demand (scripts/make-big-rig.mjs), and cut or garbage bytes.
// Every one must end in a FormatError that names the file and the reason, quickly.
//   node --test core/test/rig-errors.test.js

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { readRig, RIG_LIMITS } from '../rig/read-rig.js';
import { bigRigGLB } from '../../scripts/make-big-rig.mjs';

const DIR = fileURLToPath(new URL('../../tests/fixtures/rigs/', import.meta.url));
const bytes = (name) => new Uint8Array(readFileSync(DIR + name));

/** The error readRig rejects with, or a failure if it resolves or takes longer than ms. */
async function failure(u8, file, options = {}, ms = 5000) {
  let timer;
  const timeout = new Promise((_, reject) => {
    timer = setTimeout(() => reject(new Error(`${file}: no answer in ${ms} ms`)), ms);
  });
  try {
    await Promise.race([readRig(u8, { file, ...options }), timeout]);
  } catch (e) {
    if (/no answer in/.test(e.message)) throw e;
    assert.equal(e.name, 'FormatError', `${file}: a FormatError, not ${e.name}: ${e.message}`);
    assert.equal(e.file, file);
    assert.ok(e.message.startsWith(file), `the message names the file: ${e.message}`);
    return e;
  } finally {
    clearTimeout(timer);
  }
  assert.fail(`${file} was read as a rig`);
}

for (const file of ['no-skeleton.glb', 'no-skeleton.fbx']) {
  test(`${file}: a mesh without bones is refused with the no-skeleton message`, async () => {
    const e = await failure(bytes(file), file);
    assert.equal(e.code, 'no-skeleton');
    assert.equal(e.message, `${file} has no skeleton (no bones or joints): load a rigged character`);
  });
}

for (const ext of ['glb', 'fbx']) {
  test(`no-skin.${ext}: the skeleton is read, the unbound mesh left out with a warning`, async () => {
    const rig = await readRig(bytes(`no-skin.${ext}`), { file: `no-skin.${ext}` });
    const mixamo = await readRig(bytes(`mixamo.${ext}`), { file: `mixamo.${ext}` });
    assert.equal(rig.mesh, null);
    assert.deepEqual(rig.warnings, ['the mesh is not skinned to the skeleton: it is left out (skeleton only)']);
    const at = new Map(mixamo.joints.map((j) => [j.name, j.restWorld.position]));
    assert.deepEqual(rig.joints.map((j) => j.name).sort(), [...at.keys()].sort());
    for (const j of rig.joints) {
      assert.ok(Math.hypot(...j.restWorld.position.map((v, a) => v - at.get(j.name)[a])) < 1e-3, j.name);
    }
  });
}

test('skeleton-only.glb: an armature with no mesh is a rig without a mesh', async () => {
  const rig = await readRig(bytes('skeleton-only.glb'), { file: 'skeleton-only.glb' });
  assert.equal(rig.mesh, null);
  assert.equal(rig.joints.length, 25);
  assert.deepEqual(rig.warnings, ['the file has no mesh: only the skeleton is read']);
});

test('quadruped.fbx: four legs, a tail and a head read as a rig of 15 joints', async () => {
  const rig = await readRig(bytes('quadruped.fbx'), { file: 'quadruped.fbx' });
  assert.equal(rig.joints.length, 15);
  assert.equal(rig.joints.filter((j) => /^leg_.*lower/.test(j.name)).length, 4);
});

test('snake.glb: a skeleton that is not a humanoid still reads (the mapping refuses it, not the reader)', async () => {
  const rig = await readRig(bytes('snake.glb'), { file: 'snake.glb' });
  assert.equal(rig.joints.length, 12);
  assert.equal(rig.joints.filter((j) => j.parent === -1).length, 1);
  assert.ok(
    rig.joints.every((j, i) => j.parent === i - 1),
    'one chain, no branches',
  );
});

test('a 300,000-vertex GLB is refused quickly with the vertex limit; a raised limit reads it', async () => {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'duet-rig-'));
  try {
    const file = path.join(dir, 'big.glb');
    writeFileSync(file, bigRigGLB(300_000));
    const u8 = new Uint8Array(readFileSync(file));
    assert.ok(RIG_LIMITS.maxVertices < 300_000);
    const t = performance.now();
    const e = await failure(u8, 'big.glb');
    const ms = performance.now() - t;
    assert.equal(e.code, 'too-many-vertices');
    assert.equal(
      e.message,
      `big.glb has 300000 vertices; the limit is ${RIG_LIMITS.maxVertices}: ` +
        'decimate the mesh (a retarget target needs a few thousand)',
    );
    assert.ok(ms < 500, `refused in ${ms.toFixed(0)} ms, before decoding the mesh`);
    const rig = await readRig(u8, { file: 'big.glb', maxVertices: 400_000 });
    assert.equal(rig.mesh.positions.length / 3, 300_000);
    assert.equal(rig.joints.length, 3);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('a small limit applies to FBX meshes too, binary and ASCII, before the loader runs', async () => {
  for (const file of ['mixamo.fbx', 'mannequin-ascii.fbx']) {
    const e = await failure(bytes(file), file, { maxVertices: 500 });
    assert.equal(e.code, 'too-many-vertices');
    assert.equal(e.message.split(';')[0], `${file} has 572 vertices`);
    const rig = await readRig(bytes(file), { file, maxVertices: 572 });
    assert.equal(rig.mesh.positions.length / 3, 572);
  }
  // the count comes from the Geometry's array header, not from a parse
  const { readFBXHeader } = await import('../formats/fbx-header.js');
  assert.deepEqual(
    readFBXHeader(bytes('vrm.fbx')).geometries.map((g) => g.vertices),
    [1040],
  );
});

for (const source of ['mixamo.glb', 'vrm.fbx', 'mixamo-apose.bvh']) {
  for (const share of [0.02, 0.3, 0.6, 0.95]) {
    test(`${source} cut to ${share * 100}% is refused as damaged`, async () => {
      const whole = bytes(source);
      const e = await failure(whole.slice(0, Math.floor(whole.length * share)), source);
      assert.equal(e.code, 'damaged', e.message);
    });
  }
}

test('garbage bytes: damaged for a rig extension, unsupported for any other', async () => {
  const noise = new Uint8Array(4096);
  let x = 12345;
  for (let i = 0; i < noise.length; i++) {
    x = (x * 1103515245 + 12345) >>> 0;
    noise[i] = x >>> 24;
  }
  for (const file of ['hero.glb', 'hero.fbx', 'hero.bvh', 'hero.gltf']) {
    const e = await failure(noise, file);
    assert.equal(e.code, 'damaged');
    assert.match(e.message, /is not a readable \.\w+ file/);
  }
  assert.equal((await failure(noise, 'hero.png')).code, 'unsupported');
  assert.equal((await failure(new Uint8Array(0), 'empty.glb')).code, 'damaged');
});

test('a GLB whose JSON is broken, and a glTF that needs a second file, are refused', async () => {
  const glb = bytes('mixamo.glb');
  const broken = glb.slice();
  broken[22] = 0x7b;
  broken[23] = 0x7b; // '{{' inside the JSON chunk
  assert.equal((await failure(broken, 'broken.glb')).code, 'damaged');
  const external = new TextEncoder().encode(
    JSON.stringify({
      asset: { version: '2.0' },
      buffers: [{ uri: 'body.bin', byteLength: 10 }],
      nodes: [{ name: 'a' }],
    }),
  );
  const e = await failure(external, 'hero.gltf');
  assert.equal(e.code, 'unsupported');
  assert.match(e.message, /external file "body\.bin"/);
});

// readRig on glTF variants made from the GLB fixtures in memory: the JSON form with an embedded
// buffer, and a file whose rest pose (node transforms) is not its bind pose (inverse bind matrices).
//   node --test core/test/rig-gltf-json.test.js

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { readRig } from '../rig/read-rig.js';

const DIR = fileURLToPath(new URL('../../tests/fixtures/rigs/', import.meta.url));
const glb = (name) => new Uint8Array(readFileSync(DIR + name));

/** A GLB's JSON and binary chunk. */
function split(u8) {
  const dv = new DataView(u8.buffer, u8.byteOffset, u8.byteLength);
  const jsonLength = dv.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(u8.subarray(20, 20 + jsonLength)));
  const binAt = 20 + jsonLength;
  return { json, bin: u8.subarray(binAt + 8, binAt + 8 + dv.getUint32(binAt, true)) };
}

/** A GLB from JSON and a binary chunk (both padded to 4 bytes as the format requires). */
function join(json, bin) {
  const text = new TextEncoder().encode(JSON.stringify(json));
  const jl = (text.length + 3) & ~3,
    bl = (bin.length + 3) & ~3;
  const out = new Uint8Array(28 + jl + bl);
  const dv = new DataView(out.buffer);
  dv.setUint32(0, 0x46546c67, true);
  dv.setUint32(4, 2, true);
  dv.setUint32(8, out.length, true);
  dv.setUint32(12, jl, true);
  dv.setUint32(16, 0x4e4f534a, true);
  out.fill(0x20, 20, 20 + jl);
  out.set(text, 20);
  dv.setUint32(20 + jl, bl, true);
  dv.setUint32(24 + jl, 0x004e4942, true);
  out.set(bin, 28 + jl);
  return out;
}

test('a .gltf with its buffer embedded as a data: URI reads as the GLB', async () => {
  const { json, bin } = split(glb('vrm.glb'));
  const uri = `data:application/octet-stream;base64,${Buffer.from(bin).toString('base64')}`;
  json.buffers = [{ byteLength: bin.length, uri }];
  const text = new TextEncoder().encode(JSON.stringify(json));
  const [a, b] = [await readRig(text, { file: 'vrm.gltf' }), await readRig(glb('vrm.glb'), { file: 'vrm.glb' })];
  assert.equal(a.source.format, 'gltf');
  assert.deepEqual(a.joints, b.joints);
  assert.deepEqual(a.mesh.positions, b.mesh.positions);
  assert.deepEqual(a.mesh.skinWeight, b.mesh.skinWeight);
});

test('a rest pose that is not the bind pose: a warning, and the skin follows the rest pose', async () => {
  const bytes = glb('mixamo.glb');
  const { json, bin } = split(bytes);
  const node = json.nodes.find((n) => n.name === 'mixamorig:LeftHand');
  node.translation = node.translation.map((v, a) => v + (a === 1 ? 0.05 : 0)); // 5 cm along the bone
  const moved = await readRig(join(json, bin), { file: 'moved.glb' });
  const original = await readRig(bytes, { file: 'mixamo.glb' });
  assert.equal(moved.warnings.length, 1);
  assert.match(moved.warnings[0], /^mixamo_body was bound in another pose than the rest pose \(up to 50\.0 mm/);
  const hand = moved.joints.findIndex((j) => j.name === 'mixamorig:LeftHand');
  const [p, q] = [moved.joints[hand].restWorld.position, original.joints[hand].restWorld.position];
  const shift = [0, 1, 2].map((a) => p[a] - q[a]);
  assert.ok(Math.abs(Math.hypot(...shift) - 0.05) < 1e-6, 'the hand joint moved 5 cm');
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

// a 1x1 PNG; three decodes images with the DOM (in Node: `self is not defined`), the reader must not
const PNG = 'iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8BQDwAEhQGAhKmMIQAAAABJRU5ErkJggg==';

test('a textured GLB (an embedded PNG, a material) reads in Node, as the untextured one', async () => {
  const { json, bin } = split(glb('rigify.glb'));
  const png = Buffer.from(PNG, 'base64');
  const at = (bin.length + 3) & ~3;
  const both = new Uint8Array(at + png.length);
  both.set(bin);
  both.set(png, at);
  json.bufferViews.push({ buffer: 0, byteOffset: at, byteLength: png.length });
  json.buffers[0].byteLength = both.length;
  json.images = [{ bufferView: json.bufferViews.length - 1, mimeType: 'image/png' }];
  json.samplers = [{}];
  json.textures = [{ source: 0, sampler: 0 }];
  json.materials = [{ name: 'skin', pbrMetallicRoughness: { baseColorTexture: { index: 0 } } }];
  for (const p of json.meshes[0].primitives) p.material = 0;
  const textured = await readRig(join(json, both), { file: 'textured.glb' });
  const plain = await readRig(glb('rigify.glb'), { file: 'rigify.glb' });
  assert.deepEqual(textured.joints, plain.joints);
  assert.deepEqual(textured.mesh.positions, plain.mesh.positions);
  assert.deepEqual(textured.warnings, []);
});

test('a Draco-compressed glTF is refused with a reason, not a loader crash', async () => {
  const { json, bin } = split(glb('rigify.glb'));
  json.extensionsUsed = ['KHR_draco_mesh_compression'];
  json.extensionsRequired = ['KHR_draco_mesh_compression'];
  await assert.rejects(readRig(join(json, bin), { file: 'draco.glb' }), (e) => {
    assert.equal(e.code, 'unsupported');
    assert.equal(
      e.message,
      'draco.glb uses KHR_draco_mesh_compression, which the character reader cannot decode: ' +
        'export it uncompressed',
    );
    return true;
  });
});

test('two skinned meshes on one skeleton are merged into one mesh, indices offset', async () => {
  const { json, bin } = split(glb('snake.glb'));
  const body = json.nodes.findIndex((n) => n.mesh !== undefined);
  json.nodes.push({ name: 'second_body', mesh: json.nodes[body].mesh, skin: json.nodes[body].skin });
  json.scenes[json.scene ?? 0].nodes.push(json.nodes.length - 1);
  const two = await readRig(join(json, bin), { file: 'two.glb' });
  const one = await readRig(glb('snake.glb'), { file: 'snake.glb' });
  const n = one.mesh.positions.length / 3;
  assert.equal(two.mesh.positions.length / 3, 2 * n);
  assert.deepEqual(two.mesh.positions.subarray(3 * n), one.mesh.positions);
  const second = Array.from(two.mesh.indices.subarray(one.mesh.indices.length));
  assert.deepEqual(
    second,
    Array.from(one.mesh.indices, (i) => i + n),
  );
  assert.deepEqual(two.mesh.skinIndex.subarray(4 * n), one.mesh.skinIndex);
});

test('a glTF with no skin at all: its node tree is the skeleton, with a warning', async () => {
  const { json, bin } = split(glb('skeleton-only.glb'));
  delete json.skins;
  const rig = await readRig(join(json, bin), { file: 'nodes.glb' });
  // nothing tells the armature's own node from the root bone: it becomes the root joint
  assert.equal(rig.joints.length, 26);
  assert.equal(rig.joints[0].name, 'bones_only');
  assert.equal(rig.joints.find((j) => j.name === 'mixamorig:Hips').parent, 0);
  assert.deepEqual(rig.warnings, [
    'the file has no skin: its node tree of 26 nodes is taken as the skeleton',
    'the file has no mesh: only the skeleton is read',
  ]);
  const mixamo = await readRig(glb('mixamo.glb'), { file: 'mixamo.glb' });
  const hand = (r) => r.joints.find((j) => j.name === 'mixamorig:LeftHand').restWorld.position;
  assert.deepEqual(hand(rig), hand(mixamo));
});

test('a glTF 1.0 file and a glTF with nodes but no scene are refused with their reasons', async () => {
  const old = new TextEncoder().encode(JSON.stringify({ asset: { version: '1.0' }, nodes: [{}] }));
  await assert.rejects(
    readRig(old, { file: 'old.gltf' }),
    (e) => e.code === 'unsupported' && e.message === 'old.gltf is a glTF 1.0 file (glTF 2.0 is supported)',
  );
  const { json, bin } = split(glb('snake.glb'));
  delete json.scenes;
  delete json.scene;
  await assert.rejects(readRig(join(json, bin), { file: 'unseen.glb' }), (e) => e.code === 'no-skeleton');
});

// A valid GLB with one skinned mesh of N vertices (default 300,000) on a three-joint chain,
// for the rig reader's vertex-limit test. Made on demand, never committed (it is ~20 MB).
//
//   node scripts/make-big-rig.mjs [--vertices N] [--out FILE]   (default: a file in the temp folder)
//
// The mesh is a grid of quads standing 1.8 m high; each row is weighted to the joint below and
// the one above it, so a reader that accepts it (with a raised limit) gets a real skinned mesh.

import { writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const HEIGHT = 1.8;
const JOINTS = 3;
const COLUMNS = 100;

const pad4 = (n) => (n + 3) & ~3;

/** bigRigGLB(vertices) -> Uint8Array holding the GLB. */
export function bigRigGLB(vertices = 300_000) {
  const rows = Math.max(2, Math.ceil(vertices / COLUMNS));
  const n = rows * COLUMNS;
  const positions = new Float32Array(3 * n),
    joints = new Uint16Array(4 * n),
    weights = new Float32Array(4 * n);
  for (let r = 0; r < rows; r++) {
    const y = (HEIGHT * r) / (rows - 1);
    const s = (y / HEIGHT) * (JOINTS - 1),
      lo = Math.min(JOINTS - 2, Math.floor(s)),
      t = s - lo;
    for (let c = 0; c < COLUMNS; c++) {
      const v = r * COLUMNS + c;
      positions.set([(c / (COLUMNS - 1) - 0.5) * 0.4, y, 0], 3 * v);
      joints.set([lo, lo + 1, 0, 0], 4 * v);
      weights.set([1 - t, t, 0, 0], 4 * v);
    }
  }
  const indices = new Uint32Array(6 * (rows - 1) * (COLUMNS - 1));
  let k = 0;
  for (let r = 0; r + 1 < rows; r++) {
    for (let c = 0; c + 1 < COLUMNS; c++) {
      const a = r * COLUMNS + c;
      indices.set([a, a + 1, a + COLUMNS, a + 1, a + COLUMNS + 1, a + COLUMNS], k);
      k += 6;
    }
  }
  // joint j stands at height j * HEIGHT / (JOINTS - 1); its inverse bind moves it back down
  const step = HEIGHT / (JOINTS - 1);
  const ibm = new Float32Array(16 * JOINTS);
  for (let j = 0; j < JOINTS; j++) ibm.set([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -j * step, 0, 1], 16 * j);

  const parts = [positions, joints, weights, indices, ibm];
  const offsets = [];
  let length = 0;
  for (const p of parts) {
    offsets.push(length);
    length += pad4(p.byteLength);
  }
  const views = parts.map((p, i) => ({ buffer: 0, byteOffset: offsets[i], byteLength: p.byteLength }));
  const min = [-0.2, 0, 0],
    max = [0.2, HEIGHT, 0];
  const json = {
    asset: { version: '2.0', generator: 'duet scripts/make-big-rig.mjs' },
    scene: 0,
    scenes: [{ nodes: [0, 1] }],
    nodes: [
      { name: 'big_body', mesh: 0, skin: 0 },
      { name: 'joint_0', children: [2] },
      { name: 'joint_1', translation: [0, step, 0], children: [3] },
      { name: 'joint_2', translation: [0, step, 0] },
    ],
    skins: [{ joints: [1, 2, 3], inverseBindMatrices: 4 }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0, JOINTS_0: 1, WEIGHTS_0: 2 }, indices: 3 }] }],
    accessors: [
      { bufferView: 0, componentType: 5126, count: n, type: 'VEC3', min, max },
      { bufferView: 1, componentType: 5123, count: n, type: 'VEC4' },
      { bufferView: 2, componentType: 5126, count: n, type: 'VEC4' },
      { bufferView: 3, componentType: 5125, count: indices.length, type: 'SCALAR' },
      { bufferView: 4, componentType: 5126, count: JOINTS, type: 'MAT4' },
    ],
    bufferViews: views,
    buffers: [{ byteLength: length }],
  };
  const text = new TextEncoder().encode(JSON.stringify(json));
  const jsonLength = pad4(text.length);
  const total = 12 + 8 + jsonLength + 8 + length;
  const out = new Uint8Array(total);
  const dv = new DataView(out.buffer);
  dv.setUint32(0, 0x46546c67, true);
  dv.setUint32(4, 2, true);
  dv.setUint32(8, total, true);
  dv.setUint32(12, jsonLength, true);
  dv.setUint32(16, 0x4e4f534a, true);
  out.fill(0x20, 20, 20 + jsonLength); // JSON chunks are padded with spaces
  out.set(text, 20);
  const bin = 20 + jsonLength;
  dv.setUint32(bin, length, true);
  dv.setUint32(bin + 4, 0x004e4942, true);
  parts.forEach((p, i) => out.set(new Uint8Array(p.buffer, p.byteOffset, p.byteLength), bin + 8 + offsets[i]));
  return out;
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const arg = (name, d) => {
    const i = process.argv.indexOf(name);
    return i > 0 ? process.argv[i + 1] : d;
  };
  const vertices = Number(arg('--vertices', 300_000));
  const out = arg('--out', path.join(os.tmpdir(), `duet-big-rig-${vertices}.glb`));
  writeFileSync(out, bigRigGLB(vertices));
  console.log(`make-big-rig: wrote ${out} (${vertices} vertices)`);
}

// Cross test: the WASM engine (loaded in Node) and the native engine (build/native/duet-native)
// compute the same interaction mesh for every frame of a CMU two-person take, from the
// vertices the JS scene code makes (core/formats/bvh.js + core/scene/vertices.js).
// Data: $DUET_DATA_DIR or ../shared/data/cmu beside the repository (read in place, never
// copied). Needs `node scripts/build.mjs` first.
// SPDX-License-Identifier: GPL-3.0-or-later
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { parseBVH } from '../../core/formats/bvh.js';
import { sceneVertices } from '../../core/scene/vertices.js';
import { disposeDuetModule, interactionMeshEdges, loadDuetModule } from '../../core/solver/wasm-module.js';

const repoRoot = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const dataDir = process.env.DUET_DATA_DIR || path.resolve(repoRoot, '../shared/data/cmu');
const nativeExe = path.join(repoRoot, 'build', 'native', 'duet-native');

// A pair of files of the same take (NN_MM.bvh + KK_MM.bvh), preferring 18_01 + 19_01.
function pickPair(files) {
  if (files.includes('18_01.bvh') && files.includes('19_01.bvh')) return ['18_01.bvh', '19_01.bvh'];
  const byTake = new Map();
  for (const f of files) {
    const m = /^(\d+)_(\d+)\.bvh$/i.exec(f);
    if (!m) continue;
    if (!byTake.has(m[2])) byTake.set(m[2], []);
    byTake.get(m[2]).push(f);
  }
  for (const list of byTake.values()) if (list.length >= 2) return list.sort().slice(0, 2);
  return null;
}

test('WASM and native engines build the same interaction mesh for every frame of a CMU take', async (t) => {
  assert.ok(fs.existsSync(dataDir), `no data folder ${dataDir} (set DUET_DATA_DIR)`);
  const pair = pickPair(fs.readdirSync(dataDir).sort());
  assert.ok(pair, `no two-person take (NN_MM.bvh + KK_MM.bvh) in ${dataDir}`);
  assert.ok(fs.existsSync(nativeExe), `${nativeExe} missing: run node scripts/build.mjs`);

  const characters = pair.map((f) => parseBVH(fs.readFileSync(path.join(dataDir, f), 'utf8'), { file: f }));
  const frames = Math.min(...characters.map((c) => c.frameCount));
  const verts = sceneVertices({ fps: 1 / characters[0].frameTime, frameCount: frames, characters });
  const n = verts.count;
  t.diagnostic(`take ${pair.join(' + ')}: ${frames} frames, ${n} vertices`);
  assert.ok(n >= 40, `suspiciously few vertices: ${n}`);

  // all frames' positions, and the native engine's binary input stream
  const positions = [];
  const input = Buffer.alloc(frames * (4 + 24 * n));
  for (let f = 0; f < frames; f++) {
    const p = verts.positionsAt(f);
    for (const x of p) assert.ok(Number.isFinite(x), `frame ${f}: non-finite position`);
    positions.push(p);
    const o = f * (4 + 24 * n);
    input.writeUInt32LE(n, o);
    Buffer.from(p.buffer, p.byteOffset, p.byteLength).copy(input, o + 4);
  }

  const native = spawnSync(nativeExe, ['mesh-edges', '--bin', '--time'], { input, maxBuffer: 1 << 28 });
  assert.equal(native.status, 0, `duet-native failed: ${native.stderr}`);
  const nativeMs = /mean ([\d.]+) ms\/frame/.exec(String(native.stderr));
  const out = native.stdout;

  const module = await loadDuetModule();
  try {
    // warm-up, then time the WASM calls (copy in and out included)
    interactionMeshEdges(module, positions[0]);
    const wasm = [];
    const t0 = performance.now();
    for (let f = 0; f < frames; f++) wasm.push(interactionMeshEdges(module, positions[f]));
    const wasmMs = (performance.now() - t0) / frames;

    let off = 0;
    let totalEdges = 0;
    for (let f = 0; f < frames; f++) {
      const m = out.readUInt32LE(off);
      const nat = new Uint32Array(out.buffer.slice(out.byteOffset + off + 4, out.byteOffset + off + 4 + 8 * m));
      off += 4 + 8 * m;
      const w = wasm[f];
      assert.equal(w.length, 2 * m, `frame ${f}: WASM ${w.length / 2} edges, native ${m}`);
      for (let k = 0; k < w.length; k++) {
        if (w[k] !== nat[k])
          assert.fail(
            `frame ${f}: first difference at edge ${k >> 1}: ` +
              `WASM (${w[k & ~1]},${w[k | 1]}) native (${nat[k & ~1]},${nat[k | 1]})`,
          );
      }
      for (let k = 0; k < w.length; k += 2) assert.ok(w[k] < w[k + 1] && w[k + 1] < n, `frame ${f}: bad edge`);
      totalEdges += m;
    }
    assert.equal(off, out.length, 'native output has trailing bytes');
    t.diagnostic(`edges per frame: mean ${(totalEdges / frames).toFixed(1)}`);
    t.diagnostic(
      `mesh time per frame: WASM ${wasmMs.toFixed(3)} ms (Node, incl. copies), ` +
        `native ${nativeMs ? nativeMs[1] : '?'} ms`,
    );
  } finally {
    disposeDuetModule(module);
  }
});

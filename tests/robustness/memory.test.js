// The BVH reader's memory is a small multiple of the file: the motion is read from the bytes
// into one Float64Array (8 bytes a value, at most 4x the text), with no string per line or
// value. A 63 MB file took 2.4-2.7 GB (39-43x) before; the bound here is 8x plus Node's own.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { cmuFiles, repoRoot } from '../data-dir.js';

const MB = 1e6;

test('reading a 24 MB BVH of zero frames peaks under 8x the file plus Node', () => {
  const src = fs.readFileSync(cmuFiles()[0], 'utf8');
  const head = src.slice(0, src.indexOf('MOTION'));
  const C = 96; // CMU's channels
  const line = `${Array(C).fill('0').join(' ')}\n`;
  const frames = Math.floor((24 * MB) / line.length);
  const file = path.join(os.tmpdir(), `duet-zeros-${process.pid}.bvh`);
  fs.writeFileSync(file, `${head}MOTION\nFrames: ${frames}\nFrame Time: .0083333\n${line.repeat(frames)}`);
  const size = fs.statSync(file).size;
  const script = `
    import fs from 'node:fs';
    const { readClipFile } = await import(${JSON.stringify(path.join(repoRoot, 'core/formats/read-clip.js'))});
    const base = process.resourceUsage().maxRSS * 1024;
    const scene = await readClipFile(fs.readFileSync(${JSON.stringify(file)}), 'zeros.bvh');
    console.log(JSON.stringify({ base, peak: process.resourceUsage().maxRSS * 1024, frames: scene.frameCount }));`;
  const r = spawnSync(process.execPath, ['--input-type=module', '-e', script], { encoding: 'utf8', timeout: 60000 });
  fs.rmSync(file, { force: true });
  assert.equal(r.status, 0, r.stderr);
  const { base, peak, frames: read } = JSON.parse(r.stdout);
  assert.equal(read, frames, 'every frame read');
  const ratio = (peak - base) / size;
  console.log(
    `${(size / MB).toFixed(1)} MB file: peak RSS ${(peak / MB).toFixed(0)} MB ` +
      `(Node alone ${(base / MB).toFixed(0)} MB), ` +
      `${ratio.toFixed(1)}x the file above Node's own`,
  );
  assert.ok(ratio < 8, `the reader took ${ratio.toFixed(1)}x the file`);
});

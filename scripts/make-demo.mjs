#!/usr/bin/env node
// Writes the demo scene made by core/demo/make-demo-scene.js to public/demo/: one BVH per
// character plus scene.json. Deterministic: the same bytes on every run.
//   node scripts/make-demo.mjs [outDir]

import { mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { DEMO_TITLE, makeDemoScene } from '../core/demo/make-demo-scene.js';
import { writeBVH } from '../core/formats/bvh.js';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const outDir = resolve(process.argv[2] ?? join(root, 'public', 'demo'));

const scene = makeDemoScene({ seconds: 8, fps: 30 });
mkdirSync(outDir, { recursive: true });
const files = [];
for (const c of scene.characters) {
  writeFileSync(join(outDir, c.source.file), writeBVH(c));
  files.push(c.source.file);
}
const manifest = { name: DEMO_TITLE, fps: scene.fps, files, characters: scene.characters.map((c) => c.name) };
writeFileSync(join(outDir, 'scene.json'), JSON.stringify(manifest, null, 2) + '\n');
console.log(`wrote ${files.join(', ')} and scene.json (${scene.frameCount} frames at ${scene.fps} fps) to ${outDir}`);

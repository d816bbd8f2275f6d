#!/usr/bin/env node
// Writes the source BVH clips that scripts/make-fbx-fixtures.sh turns into FBX fixtures: the
// project's own demo scene (core/demo, Lead and Follow), cut to FRAMES frames from FIRST
// at 30 fps, written with the project's BVH writer. Deterministic: the same files every run.
//
//   node scripts/make-fbx-source-bvh.mjs <out-dir>

import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { writeBVH } from '../core/formats/bvh.js';
import { makeDemoScene } from '../core/demo/make-demo-scene.js';

const FPS = 30;
const FIRST = 60; // 2.0 s: the couple starts turning and stepping
const FRAMES = 60; // 2 s

function trim(character) {
  const C = character.channelCount;
  return {
    ...character,
    frameCount: FRAMES,
    motion: character.motion.slice(FIRST * C, (FIRST + FRAMES) * C),
    restFrame: null,
  };
}

const out = process.argv[2];
if (!out) {
  console.error('usage: make-fbx-source-bvh.mjs <out-dir>');
  process.exit(2);
}
mkdirSync(out, { recursive: true });
const scene = makeDemoScene({ fps: FPS });
if (scene.frameCount < FIRST + FRAMES) throw new Error('the demo scene is shorter than expected');
for (const c of scene.characters) {
  const file = c.source.file; // demo-lead.bvh, demo-follow.bvh
  writeFileSync(join(out, file), writeBVH(trim(c), { includeRestFrame: false }));
  console.log(`wrote ${join(out, file)} (${FRAMES} frames, ${c.joints.length} joints)`);
}

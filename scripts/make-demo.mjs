#!/usr/bin/env node
// Writes the demo scene to public/demo/: one BVH per character plus scene.json (and README.txt
// with the data's acknowledgement). Deterministic: the same bytes on every run.
//   node scripts/make-demo.mjs [outDir]              the CMU pair of core/demo/demo-defaults.js,
//                                                    copied unchanged from DUET_DATA_DIR
//                                                    (default public/capture, where the pair ships)
//   node scripts/make-demo.mjs --synthetic [outDir]  the synthetic dance of core/demo/make-demo-scene.js
import { existsSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { DEMO_TITLE, makeDemoScene } from '../core/demo/make-demo-scene.js';
import { DEMO_CREDIT, DEMO_PAIR } from '../core/demo/demo-defaults.js';
import { writeBVH } from '../core/formats/bvh.js';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const args = process.argv.slice(2);
const synthetic = args.includes('--synthetic');
const outDir = resolve(args.find((a) => !a.startsWith('--')) ?? join(root, 'public', 'demo'));
// the pair is shipped in public/capture/ (the one CMU pair the product may carry, with CMU's credit)
const dataDir = process.env.DUET_DATA_DIR || resolve(root, 'public/capture');

function writeManifest(manifest) {
  writeFileSync(join(outDir, 'scene.json'), JSON.stringify(manifest, null, 2) + '\n');
}

mkdirSync(outDir, { recursive: true });
if (synthetic) {
  const scene = makeDemoScene({ seconds: 8, fps: 30 });
  const files = [];
  for (const c of scene.characters) {
    writeFileSync(join(outDir, c.source.file), writeBVH(c));
    files.push(c.source.file);
  }
  writeManifest({ name: DEMO_TITLE, fps: scene.fps, files, characters: scene.characters.map((c) => c.name) });
  console.log(`wrote ${files.join(', ')} and scene.json (${scene.frameCount} frames at ${scene.fps} fps) to ${outDir}`);
} else {
  const missing = DEMO_PAIR.files.filter((f) => !existsSync(join(dataDir, f)));
  if (missing.length) {
    console.error(
      `make-demo: ${missing.join(', ')} not found in ${dataDir} (set DUET_DATA_DIR to the CMU folder, ` +
        'or pass --synthetic for the synthetic dance)',
    );
    process.exit(1);
  }
  // the bytes, not the file (the data folder is read-only; its mode would come along)
  for (const f of DEMO_PAIR.files) writeFileSync(join(outDir, f), readFileSync(join(dataDir, f)));
  const { title: name, files, characters } = DEMO_PAIR;
  writeManifest({ name, files, characters, credit: DEMO_CREDIT });
  writeFileSync(
    join(outDir, 'README.txt'),
    [
      `${DEMO_PAIR.title}: ${DEMO_PAIR.files.join(' + ')}, unchanged.`,
      '',
      `Source: ${DEMO_CREDIT.source}`,
      `"${DEMO_CREDIT.acknowledgement}"`,
      DEMO_CREDIT.conversion,
      `Terms: ${DEMO_CREDIT.terms}`,
      '',
    ].join('\n'),
  );
  console.log(`copied ${DEMO_PAIR.files.join(', ')} from ${dataDir}; wrote scene.json and README.txt to ${outDir}`);
}

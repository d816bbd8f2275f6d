#!/usr/bin/env node
// node scripts/make-prop-scenes.mjs OUT_DIR [carry|sit|wall ...]: writes each scene with props
// (core/demo/prop-scenes.js) as BVH files (its people) and GLB files (its props), for
// `duet retarget ... --prop FILE` and the tests. Nothing it writes is committed.
import fs from 'node:fs';
import path from 'node:path';
import { PROP_SCENES, makePropScene } from '../core/demo/prop-scenes.js';
import { writeBVH } from '../core/formats/bvh.js';
import { writePropGLB } from '../core/formats/prop-gltf-write.js';

const [out, ...names] = process.argv.slice(2);
if (!out) {
  console.error('usage: node scripts/make-prop-scenes.mjs OUT_DIR [carry|sit|wall ...]');
  process.exit(2);
}
fs.mkdirSync(out, { recursive: true });
for (const name of names.length ? names : PROP_SCENES) {
  const { characters, props } = makePropScene(name);
  for (const c of characters)
    fs.writeFileSync(path.join(out, `${c.name}.bvh`), writeBVH(c, { includeRestFrame: false }));
  for (const p of props) fs.writeFileSync(path.join(out, `${p.name}.glb`), writePropGLB(p));
  console.log(
    `${name}: ${characters
      .map((c) => `${c.name}.bvh`)
      .concat(props.map((p) => `${p.name}.glb (${p.kind})`))
      .join(', ')}`,
  );
}

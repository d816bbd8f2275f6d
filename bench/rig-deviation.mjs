#!/usr/bin/env node
// Where a rig leaves the solve: per mapped rig joint the largest distance between the rig's
// joint (core/rig/pose.js fit of the solved positions) and its solved vertex, and per rigid
// shape of the rig (core/rig/shape.js) the largest residual of the solve against it. A
// diagnostic for the rig shape term (wasm/src/solver/terms/rig_shape_term.h); native engine.
//
//   node bench/rig-deviation.mjs [TAKE_A.bvh TAKE_B.bvh] [--rig mixamo] [--end FRAME] [--w 20]
import fs from 'node:fs';
import path from 'node:path';
import { loadScene, runNativeEngine } from '../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../core/solver/solver-input.js';
import { autoMap, validateMapping } from '../core/rig/mapping.js';
import { readRig } from '../core/rig/read-rig.js';
import { rigTransfer, rigMotion } from '../core/rig/pose.js';
import { fitRotation } from '../core/solver/fit-rotations.js';
import { cmuTakes, repoRoot } from '../tests/data-dir.js';

const arg = (k, d) => {
  const i = process.argv.indexOf(`--${k}`);
  return i > 0 ? process.argv[i + 1] : d;
};
const files = process.argv.slice(2).filter((a, i, all) => a.endsWith('.bvh') && !all[i - 1]?.startsWith('--'));
const pair = files.length === 2 ? files : cmuTakes()[0];
const rigName = arg('rig', 'mixamo');
const scene = await loadScene(pair);
const ch = scene.characters[0],
  end = Math.min(Number(arg('end', Infinity)), scene.frameCount - 1);
const rig = await readRig(fs.readFileSync(path.join(repoRoot, 'tests/fixtures/rigs', `${rigName}.glb`)), {
  file: `${rigName}.glb`,
});
const t2s = validateMapping(autoMap(ch, rig), ch, rig);
const input = buildSolverInput(scene, { fps: 30, end, targets: [{ rig, targetToSource: t2s }] });
const weights = arg('w', null) === null ? {} : { rigShape: Number(arg('w')) };
const settings = settingsText({ method: 'mr', lv0: 10, lv1: 5, maxGap: 10, weights });
const { positions } = await runNativeEngine(encodeSolverInput(input), settings, { quiet: true });
const j2v = input.vertexInfo.jointToVertex[0],
  V = input.vertices,
  J = rig.joints.length;
const tr = rigTransfer(ch, rig, t2s, j2v);
const m = rigMotion(tr, { frames: input.frames, refFrameOf: (f) => input.frameMap[f], positions, vertices: V });
const worst = new Map();
for (let f = 0; f < input.frames; f++) {
  t2s.forEach((s, t) => {
    if (s < 0) return;
    const o = (f * J + t) * 3,
      p = (f * V + j2v[s]) * 3;
    const d = Math.hypot(
      m.world[o] - positions[p],
      m.world[o + 1] - positions[p + 1],
      m.world[o + 2] - positions[p + 2],
    );
    if (!(worst.get(t)?.[0] >= d)) worst.set(t, [d, f]);
  });
}
console.log('rig joint                 rig vs solve max mm (frame)');
for (const [t, [d, f]] of worst)
  console.log(`${rig.joints[t].name.padEnd(26)}${(d * 1000).toFixed(1).padStart(8)} (${f})`);
const vn = (v) => ch.joints[input.vertexInfo.vertexJoint[v]].name;
console.log('\nrigid shape (root: points)            solve residual max mm');
for (const c of input.shapeClusters) {
  let r = 0;
  for (let f = 0; f < input.frames; f++) {
    const at = (v) => [0, 1, 2].map((k) => positions[(f * V + v) * 3 + k] - positions[(f * V + c.root) * 3 + k]);
    const ds = c.points.map((p) => at(p.vertex));
    const R = fitRotation(
      c.points.map((p) => p.offset),
      ds,
    );
    c.points.forEach((p, i) => {
      const q = [0, 1, 2].map((k) => R[3 * k] * p.offset[0] + R[3 * k + 1] * p.offset[1] + R[3 * k + 2] * p.offset[2]);
      r = Math.max(r, Math.hypot(ds[i][0] - q[0], ds[i][1] - q[1], ds[i][2] - q[2]));
    });
  }
  console.log(`${vn(c.root)}: ${c.points.map((p) => vn(p.vertex)).join(' ')}`.padEnd(40), (r * 1000).toFixed(1));
}

console.log('\nsolver bone (capture joint)        target mm   error mean % (max)');
for (const b of input.bones.filter((x) => x.character === 0)) {
  const P = input.positions,
    tgt = Math.hypot(...[0, 1, 2].map((k) => P[3 * b.a + k] - P[3 * b.b + k])) * b.lengthScale;
  let sum = 0,
    max = 0;
  for (let f = 0; f < input.frames; f++) {
    const l = Math.hypot(...[0, 1, 2].map((k) => positions[(f * V + b.a) * 3 + k] - positions[(f * V + b.b) * 3 + k]));
    const e = Math.abs(l - tgt) / tgt;
    sum += e;
    max = Math.max(max, e);
  }
  const mean = ((100 * sum) / input.frames).toFixed(2);
  console.log(
    `${ch.joints[b.joint].name.padEnd(34)}${(tgt * 1000).toFixed(1).padStart(8)}   ${mean} (${(100 * max).toFixed(2)})`,
  );
}

import fs from 'node:fs';
import { loadScene, runNativeEngine } from './bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from './core/solver/solver-input.js';
import { autoMap, validateMapping } from './core/rig/mapping.js';
import { readRig } from './core/rig/read-rig.js';
import { rigTransfer, rigMotion } from './core/rig/pose.js';
const D = '../shared/data/cmu/';
const scene = await loadScene([D + '18_01.bvh', D + '19_01.bvh']);
const ch = scene.characters[0];
const rig = await readRig(fs.readFileSync('tests/fixtures/rigs/mixamo.glb'), { file: 'mixamo.glb' });
const t2s = validateMapping(autoMap(ch, rig), ch, rig);
const input = buildSolverInput(scene, { fps: 30, end: 120, targets: [{ rig, targetToSource: t2s }] });
const { positions } = await runNativeEngine(encodeSolverInput(input), settingsText({ method: 'mr', lv0: 10, lv1: 5, maxGap: 10 }), { quiet: true });
const tr = rigTransfer(ch, rig, t2s, input.vertexInfo.jointToVertex[0]);
const m = rigMotion(tr, { frames: input.frames, refFrameOf: (f) => input.frameMap[f], positions, vertices: input.vertices });
const J = rig.joints.length, j2v = input.vertexInfo.jointToVertex[0];
const worst = new Map();
for (let f = 0; f < input.frames; f++) t2s.forEach((s, t) => { if (s < 0) return; const o = (f*J+t)*3, p = (f*input.vertices + j2v[s])*3;
  const d = Math.hypot(m.world[o]-positions[p], m.world[o+1]-positions[p+1], m.world[o+2]-positions[p+2]); const n = rig.joints[t].name; if (!(worst.get(n)?.[0] >= d)) worst.set(n, [d, f]); });
console.log([...worst].map(([n, [d, f]]) => `${n.replace('mixamorig:','')} ${(d*1000).toFixed(1)}@${f}`).join('\n'));
// solved bone lengths vs targets for the first frame
const V = input.vertices;
for (const b of input.bones.filter(b => b.character === 0).slice(0, 30)) {
  const r = Math.hypot(...[0,1,2].map(k => input.positions[3*b.a+k]-input.positions[3*b.b+k]));
  const l = Math.hypot(...[0,1,2].map(k => positions[3*b.a+k]-positions[3*b.b+k]));
  console.log(ch.joints[b.joint].name.padEnd(20), (r*b.lengthScale).toFixed(3), l.toFixed(3));
}

#!/usr/bin/env node
// bench:props (issue 18): the generated prop scenes (core/demo/prop-scenes.js) retargeted at
// +-20 % with the native engine: the props' measures against the naive retarget (contact points'
// distance change, deepest capsule in a prop against the input's, fixed props' displacement,
// moving props' rigidity); then the paper's section 6.4 case: the carry retargeted to 10 % larger
// carriers with balance on, with and without the box: the share of body-frames whose centre of
// gravity is over the support polygon, and the worst distance; the lean (the carry with the hips
// pushed back to within millimetres of the heels) is the one that strains balance: its centre of
// gravity leaves the polygon at 10 % larger with balance off. Options: --weights k=v,... (w.*).
import { makePropScene, PROP_SCENES } from '../core/demo/prop-scenes.js';
import { makeScene } from '../core/scene/scene.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../core/solver/solver-input.js';
import { runNativeEngine } from '../bin/commands/retarget.js';
import { readPropFile } from '../core/formats/prop-file.js';
import { writePropGLB } from '../core/formats/prop-gltf-write.js';
import { tableHeader, tableRow } from './markdown.js';

const args = process.argv.slice(2);
const weights = Object.fromEntries(
  (args[args.indexOf('--weights') + 1] && args.includes('--weights')
    ? args[args.indexOf('--weights') + 1].split(',')
    : []
  )
    .map((kv) => kv.split('='))
    .map(([k, v]) => [k, Number(v)]),
);
// w.balance's default (20, settings-schema.js) was tuned on the lean case alone (the smallest weight
// that holds it within the measure's 1 mm on every frame); the paper's 5, which leaves 2 mm, beside it
const BALANCE_PAPER = { balance: 5 };
const only = args.includes('--case') ? args[args.indexOf('--case') + 1].split(',') : PROP_SCENES;

export async function solveProps(name, scale, { props = true, balance = false, extra = {}, scales = null } = {}) {
  const made = makePropScene(name);
  const scene = makeScene(made.characters);
  // through the GLB file, as `duet retarget --prop` reads it: a mesh prop's samples and hull
  scene.props = props
    ? made.props.map((p) => ({ ...readPropFile(writePropGLB(p), `${p.name}.glb`, { fps: 30 }), kind: p.kind }))
    : [];
  const input = buildSolverInput(scene, { fps: 30 });
  const text = settingsText({
    scale: scales ?? made.characters.map(() => scale),
    threads: 1,
    balance,
    weights: { ...weights, ...extra },
  });
  const { report } = await runNativeEngine(encodeSolverInput(input), text, { quiet: true });
  return report;
}

const f = (v, d = 1) => Number(v).toFixed(d);
if (import.meta.url === `file://${process.argv[1]}`) {
  const moved = ['fixed moved mm', 'rigidity %', 'bone err %', 'ms'];
  console.log(tableHeader(['case', 'scale', 'contact change mm (naive)', 'pairs', 'deepest mm (input)', ...moved]));
  for (const name of only)
    for (const scale of [1.2, 0.8]) {
      const r = await solveProps(name, scale);
      const p = r.props.result,
        n = r.props.naive;
      const contact = `${f(p.contactChangeMm)} (${f(n.contactChangeMm)})`;
      const deepest = `${f(p.penetrationMaxMm)} (${f(p.referencePenetrationMaxMm)})`;
      const rest = [f(p.fixedDisplacementMaxMm, 3), f(p.rigidityMaxPct, 3), f(r.metrics.boneErrorPct, 2)];
      console.log(tableRow([name, scale, contact, p.contactPairs, deepest, ...rest, f(r.timing.totalMs, 0)]));
    }
  if (only.includes('carry')) {
    console.log(
      '\nSection 6.4: the carry with 10 % larger carriers (both, or the first only), ' +
        'the lean (the carry with the hips' +
        ' pushed back to the heels in turn) with both 10 % larger, and the sitter 10 % larger' +
        ' (a stool it rests on is support), balance off and on, with and without the prop',
    );
    const shares = ['supported share (naive; input)', 'worst mm (naive; input)', 'body-frames', 'contact change mm'];
    console.log(tableHeader(['case', 'scales', 'props', 'balance (w)', ...shares]));
    for (const [name, scales, extra] of [
      ['carry', [1.1, 1.1], {}],
      ['carry', [1.1, 1], {}],
      ['lean', [1.1, 1.1], {}],
      ['lean', [1.1, 1.1], BALANCE_PAPER],
      ['sit', [1.1], {}],
      ['sit', [1.1], BALANCE_PAPER],
    ])
      for (const props of [true, false])
        for (const balance of [false, true]) {
          const r = await solveProps(name, 1.1, { props, balance, scales, extra });
          const b = r.balance.result,
            n = r.balance.naive,
            i = r.balance.input;
          const share = `${f(100 * b.supportedShare)}% (${f(100 * n.supportedShare)}%; ${f(100 * i.supportedShare)}%)`;
          const worst = `${f(b.worstMm)} (${f(n.worstMm)}; ${f(i.worstMm)})`;
          const on = balance ? `on (${extra.balance ?? 'default'})` : 'off';
          const contact = props ? f(r.props.result.contactChangeMm) : '-';
          console.log(tableRow([name, scales.join(', '), props ? 'yes' : 'none', on, share, worst, b.frames, contact]));
        }
  }
}

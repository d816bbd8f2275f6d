#!/usr/bin/env node
// Retargeting onto users' rigs on every CMU pair: each performer onto a different fixture rig
// (tests/fixtures/rigs), through the CLI (duet retarget --target), the report's measures on
// the rigs against the naive rotation copy. Writes build/bench/rigs.md and rigs.json.
//
//   node bench/rigs.mjs [--engine native|wasm] [--take 22_07] [CLI options: --limb-ik, --weight rigShape=100, ...]
// The rigs are solved with --clean-foot-skate (the bars ask planted feet to stand still; by
// default they follow the input's own skate, about 10 mm on these takes).
import fs from 'node:fs';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { cmuTakes, repoRoot } from '../tests/data-dir.js';

const RIGS = ['mixamo', 'mannequin', 'rigify', 'vrm'];
const arg = (k, d) => {
  const i = process.argv.indexOf(`--${k}`);
  return i > 0 ? process.argv[i + 1] : d;
};
const engine = arg('engine', 'native'),
  only = arg('take', null);
const OWN = new Set(['--engine', '--take']);
const passed = process.argv.slice(2).filter((a, i, all) => !OWN.has(a) && !OWN.has(all[i - 1]));
export const RIG_OPTIONS = ['--clean-foot-skate'];
const EXTRA = [...RIG_OPTIONS, ...passed];
const outDir = path.join(repoRoot, 'build/bench');
fs.mkdirSync(outDir, { recursive: true });

/** One CLI run; its report. */
export function runPair([A, B], [rigA, rigB], { engine: eng = engine, extra = RIG_OPTIONS } = {}) {
  const dir = fs.mkdtempSync(path.join(outDir, 'rigs-'));
  const report = path.join(dir, 'report.json');
  const rig = (n) => path.join(repoRoot, 'tests/fixtures/rigs', `${n}.glb`);
  const args = [
    'retarget',
    A,
    B,
    '--target',
    `0=${rig(rigA)}`,
    '--target',
    `1=${rig(rigB)}`,
    '--engine',
    eng,
    '--out',
    dir,
    '--report',
    report,
    '--quiet',
    ...extra,
  ];
  const r = spawnSync(process.execPath, [path.join(repoRoot, 'bin/duet.js'), ...args], { encoding: 'utf8' });
  if (r.status !== 0) throw new Error(r.stderr);
  const rep = JSON.parse(fs.readFileSync(report, 'utf8'));
  fs.rmSync(dir, { recursive: true, force: true });
  return rep;
}

/** The figures of one report, per take and rig pair. */
export function figures(rep) {
  const m = rep.rigMetrics;
  return {
    take: rep.characters.map((c) => c.name).join('+'),
    rigs: rep.characters.map((c) => c.target.rig).join('+'),
    contactMm: m.result.contactErrorMm,
    naiveContactMm: m.naive.contactErrorMm,
    contactPairFrames: m.result.contactPairFrames,
    boneMeanPct: m.solved.boneError.map((b) => b.meanPct),
    boneMaxPct: m.solved.boneError.map((b) => b.maxPct),
    // the rigs' mapped bones in the rigs' own motion (what the user gets, by forward kinematics)
    mappedBoneMaxPct: m.result.mappedBoneError?.map((b) => b.maxPct) ?? [],
    // the solver's vertices against the rigs' lengths (how far the solve is from the rigs' shape)
    solvedMappedBoneMaxPct: m.solved.mappedBoneError?.map((b) => b.maxPct) ?? [],
    footSlideMm: m.result.footSlideMm,
    footSlideMaxMm: m.result.footSlideMaxMm,
    naiveFootSlideMm: m.naive.footSlideMm,
    penetrationMm: m.result.penetrationMaxMm,
    naivePenetrationMm: m.naive.penetrationMaxMm,
    // the input's own interaction: the capture with its own capsules (older reports: on the rigs' capsules)
    inputPenetrationMm: (m.capture ?? m.reference).penetrationMaxMm,
    inputOnRigCapsulesMm: m.reference.penetrationMaxMm,
    solvedPenetrationMm: m.solved.penetrationMaxMm,
    solvedFootSlideMaxMm: m.solved.footSlideMaxMm,
    rigDeviationMm: rep.characters.map((c) => c.target.rigMaxDeviationMm),
    totalMs: rep.timing.totalMs,
  };
}

if (import.meta.url === `file://${process.argv[1]}`) {
  const rows = [];
  cmuTakes().forEach((pair, i) => {
    if (only && !pair.some((f) => path.basename(f).includes(only))) return;
    const rigs = [RIGS[i % RIGS.length], RIGS[(i + 1) % RIGS.length]];
    const row = figures(runPair(pair, rigs, { extra: EXTRA }));
    rows.push(row);
    const contact = `contact ${row.contactMm?.toFixed(1)} mm (naive ${row.naiveContactMm?.toFixed(1)})`;
    process.stderr.write(`${row.take} on ${row.rigs}: ${contact}\n`);
  });
  const f = (x, d = 1) => (x === null || x === undefined ? '-' : x.toFixed(d));
  const head = [
    'take',
    'rigs',
    'contact error mm (naive copy)',
    'solve bone error vs rig mean % (max; max of mapped bones)',
    'rig mapped bones max %',
    'foot slide mm mean/max (naive)',
    'deepest overlap mm (naive, input; capture on rig capsules)',
    'rig vs solve max mm',
  ];
  const cells = (r) => [
    r.take,
    r.rigs,
    `${f(r.contactMm)} (${f(r.naiveContactMm)})`,
    r.boneMeanPct
      .map((x, k) => `${f(x, 2)} (${f(r.boneMaxPct[k], 1)}; ${f(r.solvedMappedBoneMaxPct[k], 1)})`)
      .join(', '),
    r.mappedBoneMaxPct.map((x) => f(x, 4)).join(', '),
    `${f(r.footSlideMm, 2)}/${f(r.footSlideMaxMm, 1)} (${f(r.naiveFootSlideMm, 1)})`,
    `${f(r.penetrationMm)} (${f(r.naivePenetrationMm)}, ${f(r.inputPenetrationMm)}; ${f(r.inputOnRigCapsulesMm)})`,
    r.rigDeviationMm.map((x) => f(x)).join(', '),
  ];
  const line = (xs) => `| ${xs.join(' | ')} |`;
  const md = [line(head), line(head.map(() => '---')), ...rows.map((r) => line(cells(r)))];
  fs.writeFileSync(path.join(outDir, 'rigs.md'), `${md.join('\n')}\n`);
  fs.writeFileSync(path.join(outDir, 'rigs.json'), JSON.stringify(rows, null, 2));
  console.log(md.join('\n'));
}

// bench:paper --tight (issue #13, tight contacts): MR as before the bone error bar (boneErrorBar 0:
// Lv0 stops at its iterations), at the defaults (Lv0 chunks above the bar run on in stages with a
// heavier bone weight, up to lv0Max) and as the first bar had it (boneWeightAboveBar 1, lv0Max 20:
// the same objective iterated on; the Gauss-Newton polish, polishIterations, is off), on every take at
// +-10/15/20 %, the demo (22/23 #17 at its opening 1.2 / 0.85) and the old synthetic demo's
// embrace (core/demo/make-demo-scene.js, 8 s at 30 fps, at 1.1 / 1, 1 / 1.1, 1.1 / 0.9, 1.2 / 1 and
// three more: its input's capsules overlap 73 mm). Bone error, detail kept, border ratio, time and
// its ratio to the "before" run of the same case (all in this run, one thread), Lv0 iterations
// (before -> defaults (first bar)).
import { runNativeEngine } from '../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../core/solver/solver-input.js';
import { makeDemoScene } from '../core/demo/make-demo-scene.js';
import { DEMO_SCALES } from '../core/demo/demo-defaults.js';

const fmt = (v, d = 2) => (v === null || v === undefined ? '-' : Number(v).toFixed(d));

/** The goal of issue #13: bone error at most 2 % of the scale change (0.2 % at +-10 %), in percent. */
export const goalPct = (scale) => 2 * Math.max(...scale.map((s) => Math.abs(s - 1)));

/** The cases of one take: its scalings, plus the demo's opening when it is the demo pair. */
export function takeCases(take, bytes) {
  const cases = [0.1, 0.15, 0.2].map((s) => ({
    take,
    label: `+-${Math.round(s * 100)} %`,
    scale: [1 + s, 1 - s],
    bytes,
  }));
  if (take.startsWith('22_17'))
    cases.push({ take: `${take} (demo)`, label: DEMO_SCALES.join(' / '), scale: DEMO_SCALES, bytes });
  return cases;
}

/**
 * The embrace at the +-10 % analogues (either character at 1.1, both changed: goal 0.2 %), at 1.2 / 1 (the
 * issue's case), then either character at 1.2 or 0.8 and both changed.
 */
export function embraceCases() {
  const bytes = encodeSolverInput(buildSolverInput(makeDemoScene({ seconds: 8, fps: 30 }), { fps: 30 }));
  const scales = [
    [1.1, 1],
    [1, 1.1],
    [1.1, 0.9],
    [1.2, 1],
    [1, 1.2],
    [0.8, 1],
    [1.2, 0.85],
  ];
  return scales.map((scale) => ({ take: 'synthetic embrace', label: scale.join(' / '), scale, bytes }));
}

async function solve(c, settings, repeat) {
  const text = settingsText({ scale: c.scale, threads: 1, ...settings });
  const { report } = await runNativeEngine(c.bytes, text, { quiet: true, repeat });
  return report;
}

/** Each case before, at the defaults (tuned: settings over the defaults) and as the first bar had it. */
export async function tightRows(cases, repeat, tuned = {}) {
  const rows = [];
  for (const c of cases) {
    const before = await solve(c, { boneErrorBar: 0 }, repeat);
    const now = await solve(c, tuned, repeat);
    const first = await solve(c, { boneWeightAboveBar: 1, lv0Max: 20, ...tuned }, repeat);
    const r = { take: c.take, label: c.label, goal: goalPct(c.scale), before, now, first };
    rows.push(r);
    const b = (x) => fmt(x.metrics.boneErrorPct, 3);
    process.stderr.write(
      `tight ${c.take} ${c.label}: bone ${b(before)} -> ${b(now)} x${fmt(now.timing.totalMs / before.timing.totalMs)}` +
        ` (first bar ${b(first)} x${fmt(first.timing.totalMs / before.timing.totalMs)}), goal ${fmt(r.goal, 1)}\n`,
    );
  }
  return rows;
}

const row = (cells) => `| ${cells.join(' | ')} |\n`;

export function tightMarkdown(rows) {
  let md =
    '\n## Tight contacts (issue #13): MR before -> at the defaults (the first bar: one weight, lv0Max 20)\n\n' +
    'Goal: bone error at most 2 % of the scale change (0.2 % at +-10 %, 0.4 % at +-20 %) at no more than 2x the ' +
    'time of the "before" run (boneErrorBar 0). Times: the solve (report totalMs), one thread.\n\n' +
    row([
      'Take',
      'Scaling',
      'Bone error (%)',
      'Goal (%)',
      'Met',
      'Detail kept',
      'Border ratio',
      'ms',
      'Time ratio',
      'Lv0 iterations',
    ]) +
    row(Array(10).fill('---'));
  for (const r of rows) {
    const [a, b, p] = [r.before, r.now, r.first];
    const three = (f, d) => `${fmt(f(a), d)} -> ${fmt(f(b), d)} (${fmt(f(p), d)})`;
    md += row([
      r.take,
      r.label,
      three((x) => x.metrics.boneErrorPct, 3),
      fmt(r.goal, 1),
      `${b.metrics.boneErrorPct <= r.goal ? 'yes' : 'no'} (${p.metrics.boneErrorPct <= r.goal ? 'yes' : 'no'})`,
      three((x) => x.fidelity.detailKept, 3),
      three((x) => x.fidelity.borderAccelerationRatio, 2),
      three((x) => x.timing.totalMs, 0),
      `${fmt(b.timing.totalMs / a.timing.totalMs)} (${fmt(p.timing.totalMs / a.timing.totalMs)})`,
      `${a.stats.lv0.length} -> ${b.stats.lv0.length} (${p.stats.lv0.length})`,
    ]);
  }
  return md;
}

// bench:paper --tight (issue #13, tight contacts): MR at the default settings with the
// Gauss-Newton window polish off (polishBoneError 0: the solver before it) and on (POLISH_BAR),
// on every take at +-10/15/20 %, the demo (22/23 #17 at its opening 1.2 / 0.85) and the old
// synthetic demo's embrace (core/demo/make-demo-scene.js, 8 s at 30 fps, lead 1.2: its input's
// capsules overlap 73 mm). Bone error, detail kept, border ratio, time and its ratio to the
// polish-off run of the same case (both in this run), windows above the bar and polished.
import { runNativeEngine } from '../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../core/solver/solver-input.js';
import { makeDemoScene } from '../core/demo/make-demo-scene.js';
import { DEMO_SCALES } from '../core/demo/demo-defaults.js';
import { SETTINGS } from '../core/solver/settings-schema.js';

const fmt = (v, d = 2) => (v === null || v === undefined ? '-' : Number(v).toFixed(d));
// the polish run's bar: the default, or while the polish is off by default, issue #13's goal
export const POLISH_BAR = SETTINGS.find((s) => s.key === 'polishBoneError').default || 0.02;

/** The goal of issue #13: bone error at most 2 % of the scale change (0.2 % at +-10 %). */
export const goalPct = (scale) => 2 * 100 * 0.01 * Math.max(...scale.map((s) => Math.abs(s - 1)));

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

export function embraceCase() {
  const input = buildSolverInput(makeDemoScene({ seconds: 8, fps: 30 }), { fps: 30 });
  return { take: 'synthetic embrace', label: '1.2 / 1', scale: [1.2, 1], bytes: encodeSolverInput(input) };
}

async function solve(c, polishBoneError, repeat, extra) {
  const text = settingsText({ scale: c.scale, threads: 1, polishBoneError, ...extra });
  const { report } = await runNativeEngine(c.bytes, text, { quiet: true, repeat });
  return report;
}

/** Each case with the polish off and on (polish: other settings of the "on" run, for tuning). */
export async function tightRows(cases, repeat, polish = {}) {
  const rows = [];
  for (const c of cases) {
    const off = await solve(c, 0, repeat, {});
    const on = await solve(c, polish.polishBoneError ?? POLISH_BAR, repeat, polish);
    const r = { take: c.take, label: c.label, goal: goalPct(c.scale), off, on };
    rows.push(r);
    process.stderr.write(
      `tight ${c.take} ${c.label}: bone ${fmt(off.metrics.boneErrorPct, 3)} -> ${fmt(on.metrics.boneErrorPct, 3)} %` +
        ` (goal ${fmt(r.goal, 1)}), x${fmt(on.timing.totalMs / off.timing.totalMs)} time, ` +
        `${on.polish.windowsPolished}/${on.polish.windowsAboveBar} windows\n`,
    );
  }
  return rows;
}

const row = (cells) => `| ${cells.join(' | ')} |\n`;

export function tightMarkdown(rows) {
  let md =
    '\n## Tight contacts (issue #13): MR (default) without -> with the Gauss-Newton window polish\n\n' +
    'Goal: bone error at most 2 % of the scale change (0.2 % at +-10 %, 0.4 % at +-20 %) at no more than 2x the ' +
    'time of the polish-off run (same run, one thread).\n\n' +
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
      'Windows polished / above bar',
    ]) +
    row(Array(10).fill('---'));
  for (const r of rows) {
    const a = r.off,
      b = r.on;
    md += row([
      r.take,
      r.label,
      `${fmt(a.metrics.boneErrorPct, 3)} -> ${fmt(b.metrics.boneErrorPct, 3)}`,
      fmt(r.goal, 1),
      b.metrics.boneErrorPct <= r.goal ? 'yes' : 'no',
      `${fmt(a.fidelity.detailKept, 3)} -> ${fmt(b.fidelity.detailKept, 3)}`,
      `${fmt(a.fidelity.borderAccelerationRatio)} -> ${fmt(b.fidelity.borderAccelerationRatio)}`,
      `${fmt(a.timing.totalMs, 0)} -> ${fmt(b.timing.totalMs, 0)}`,
      fmt(b.timing.totalMs / a.timing.totalMs),
      `${b.polish.windowsPolished} / ${b.polish.windowsAboveBar} of ${b.windows.length}`,
    ]);
  }
  return md;
}

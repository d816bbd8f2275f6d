// npm run bench:paper: the paper's experiments on the CMU takes, native engine, one thread.
// For every take at 30 fps and scalings +-10/15/20 % (first character up, second down): the
// naive retarget, SP with 10/20/30 iterations, MR with two keyframe counts and (Lv0, Lv1) of
// (10,5), (15,5), (10,10); and FD vs CS reconstruction error against keyframe count (Figure 3).
// Beside the default local-global solver (Anderson-accelerated), MR (10,5) without the
// acceleration and the Gauss-Newton solver (the paper's formulation): SP 10 and MR (10,5) at
// every scaling, and at +-20 % the bone error of SP after every iteration of
// both solvers against time, with the MR runs as points (equal-time plot). Last, speed on a 10 s
// clip. Prints markdown tables shaped like the paper's Tables 1-4; writes
// build/bench/paper.{md,json}, figure3.svg and equal-time.svg. Times are the fastest of --repeat
// runs (default 3); Gauss-Newton runs once (seconds per run). Then the fidelity tables (issue
// #13, bench/fidelity.js); --fidelity-only runs just those; --tight only the tight-contact table
// (bench/tight-contacts.js).
import fs from 'node:fs';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { cmuTakes, repoRoot } from '../tests/data-dir.js';
import { loadScene, NATIVE_ENGINE, runNativeEngine } from '../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../core/solver/solver-input.js';
import { figure3Svg } from './figure3-svg.js';
import { equalTimeSvg } from './equal-time-svg.js';
import { pingPongInput } from './long-input.js';
import { fidelityMarkdown, fidelityRows } from './fidelity.js';
import { embraceCases, takeCases, tightMarkdown, tightRows } from './tight-contacts.js';
import { tableHeader, tableRow } from './markdown.js';

const args = process.argv.slice(2);
const opt = (name, def) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 ? args[i + 1] : def;
};
const repeat = Number(opt('repeat', 3));
const only = opt('take', null);
const fidelityOnly = args.includes('--fidelity-only');
const tightOnly = args.includes('--tight');
const outDir = path.join(repoRoot, 'build/bench');
fs.mkdirSync(outDir, { recursive: true });

const SCALINGS = [0.1, 0.15, 0.2];
const SP_ITERATIONS = [10, 20, 30];
const MR_ITERATIONS = [
  [10, 5],
  [15, 5],
  [10, 10],
];
const fmt = (v, d = 2) => (v === null || v === undefined ? '-' : Number(v).toFixed(d));

const results = [];
const fidelity = [];
const figure3 = [];
const equalTime = [];
let longest = null,
  longestTake = '';
let md =
  `# Duet: the paper's experiments\n\nNative engine, one thread, 30 fps, ${new Date().toISOString().slice(0, 10)}, ` +
  `${process.platform} ${(await import('node:os')).cpus()[0]?.model ?? ''}. ` +
  `Times: fastest of ${repeat} runs in one process ` +
  '(ms; after the first run the factorisations are reused, as after a slider change).\n' +
  'Joint velocity difference: eq. 6 in (m/s)^2. ' +
  'Contact: mean change of inter-character vertex distances under 25 cm (mm).\n' +
  'Solver: local-global with Anderson acceleration unless marked GN (Gauss-Newton with backtracking), ' +
  "GN plain (the paper's iteration, full steps) or no AA (plain local-global).\n";

if (tightOnly) {
  // --tight [--take T] [--bar X] [--lv0-max N]: only the tight-contact table (settings to tune)
  const tuned = {};
  if (opt('bar', null) !== null) tuned.boneErrorBar = Number(opt('bar'));
  if (opt('lv0-max', null) !== null) tuned.lv0Max = Number(opt('lv0-max'));
  const cases = [];
  for (const [A, B] of cmuTakes()) {
    const take = `${path.basename(A, '.bvh')}+${path.basename(B, '.bvh')}`;
    if (only && !take.includes(only)) continue;
    cases.push(...takeCases(take, encodeSolverInput(buildSolverInput(await loadScene([A, B]), { fps: 30 }))));
  }
  if (!only || 'synthetic embrace'.includes(only)) cases.push(...embraceCases());
  const rows = await tightRows(cases, repeat, tuned);
  const table =
    `Settings over the defaults: ${JSON.stringify(tuned)}; times: fastest of ${repeat}.\n` + tightMarkdown(rows);
  fs.writeFileSync(path.join(outDir, 'tight.md'), table);
  const brief = (x) => ({ metrics: x.metrics, fidelity: x.fidelity, timing: x.timing, polish: x.polish });
  const json = rows.map((r) => ({ ...r, before: brief(r.before), now: brief(r.now), first: brief(r.first) }));
  fs.writeFileSync(path.join(outDir, 'tight.json'), JSON.stringify(json, null, 1));
  console.log(table);
  process.exit(0);
}

for (const [A, B] of cmuTakes()) {
  const take = `${path.basename(A, '.bvh')}+${path.basename(B, '.bvh')}`;
  if (only && !take.includes(only)) continue;
  const scene = await loadScene([A, B]);
  const input = buildSolverInput(scene, { fps: 30 });
  const bytes = encodeSolverInput(input);
  if (!longest || input.frames > longest.frames) {
    longest = input;
    longestTake = take;
  }
  const sceneFile = path.join(outDir, `${take}.scene.bin`);
  fs.writeFileSync(sceneFile, bytes);
  fidelity.push(...(await fidelityRows(take, [A, B], scene, input, bytes, repeat)));
  if (fidelityOnly) continue;
  // Figure 3: reconstruction error against keyframe count
  const counts = [];
  for (let n = 4; n <= Math.min(60, input.frames); n += Math.max(1, Math.round(input.frames / 40))) counts.push(n);
  const curve = { take, frames: input.frames, fd: [], cs: [] };
  for (const method of ['fd', 'cs']) {
    const r = spawnSync(NATIVE_ENGINE, ['keyframes', sceneFile, method, counts.join(',')], { encoding: 'utf8' });
    if (r.status !== 0) throw new Error(r.stderr);
    curve[method] = r.stdout
      .trim()
      .split('\n')
      .map((l) => JSON.parse(l));
  }
  figure3.push(curve);
  const kfCounts = [Math.round(input.frames / 8), Math.round(input.frames / 5)];
  for (const s of SCALINGS) {
    const base = { scale: [1 + s, 1 - s], threads: 1 };
    const rows = [];
    const run = async (label, settings) => {
      const { report } = await runNativeEngine(bytes, settingsText({ ...base, ...settings }), {
        quiet: true,
        repeat: settings.solver === 'gn' ? 1 : repeat,
      });
      rows.push({ label, settings, report });
      process.stderr.write(
        `${take} +-${s * 100}% ${label}: bone ${report.metrics.boneErrorPct.toFixed(3)}% ` +
          `in ${report.timing.totalMs.toFixed(1)} ms\n`,
      );
      return report;
    };
    for (const n of SP_ITERATIONS) await run(`SP ${n}`, { method: 'sp', spIterations: n });
    for (const k of kfCounts)
      for (const [l0, l1] of MR_ITERATIONS)
        await run(`MR ${k} kf (${l0},${l1})`, { method: 'mr', keyframes: k, maxGap: 1000000, lv0: l0, lv1: l1 });
    await run(`MR ${kfCounts[0]} kf (10,5) no Anderson`, {
      method: 'mr',
      keyframes: kfCounts[0],
      maxGap: 1000000,
      lv0: 10,
      lv1: 5,
      anderson: 0,
    });
    await run('SP 10 GN', { method: 'sp', spIterations: 10, solver: 'gn' });
    await run('SP 10 GN plain', { method: 'sp', spIterations: 10, solver: 'gn', backtracking: false });
    await run(`MR ${kfCounts[0]} kf (10,5) GN`, {
      method: 'mr',
      keyframes: kfCounts[0],
      maxGap: 1000000,
      lv0: 10,
      lv1: 5,
      solver: 'gn',
    });
    // equal time: SP's bone error after each iteration against the time spent (warm, as the
    // table's times: the second of two runs in one process), both solvers at +-20 %
    const trace = { take, scaling: s, sp: {}, mr: [] };
    for (const solver of s === 0.2 ? ['lg', 'gn'] : ['lg']) {
      const { report } = await runNativeEngine(
        bytes,
        settingsText({ ...base, method: 'sp', spIterations: 30, solver }),
        { quiet: true, repeat: solver === 'gn' ? 1 : 2 },
      );
      trace.sp[solver] = report.stats.sp.map((x) => ({ ms: x.ms, boneErrorPct: x.boneErrorPct }));
    }
    for (const r of rows)
      if (r.settings.method === 'mr')
        trace.mr.push({
          label: r.label,
          solver: r.settings.solver ?? 'lg',
          ms: r.report.timing.totalMs,
          boneErrorPct: r.report.metrics.boneErrorPct,
        });
    equalTime.push(trace);
    const naive = rows[0].report.naive;
    results.push({
      take,
      frames: input.frames,
      scaling: s,
      naive,
      rows: rows.map((r) => ({
        label: r.label,
        settings: r.settings,
        metrics: r.report.metrics,
        timing: r.report.timing,
        keyframes: r.report.keyframes.length,
      })),
    });
    md +=
      `\n## ${take} (${input.frames} frames), scaled +${s * 100}% / -${s * 100}%\n\n` +
      tableHeader([
        'Method',
        'Keyframes',
        'Lv0',
        'Lv1',
        'Bone length error (%)',
        'Joint velocity difference',
        'Lv0 (ms)',
        'Total (ms)',
        'Contact (mm)',
        'Penetration max (mm)',
        'Foot slide max (mm)',
        'Laplacian energy',
      ]) +
      '\n';
    // one row: the run's settings and times, and its measures m (report.metrics)
    const line = (method, keyframes, lv0, lv1, m, lv0Ms, totalMs) =>
      tableRow([
        ...[method, keyframes, lv0, lv1, fmt(m.boneErrorPct), fmt(m.jointVelocityDiff, 4), lv0Ms, totalMs],
        ...[fmt(m.contactErrorMm, 1), fmt(m.penetrationMaxMm, 1), fmt(m.footSlideMaxMm, 1), fmt(m.laplacianEnergy, 3)],
      ]) + '\n';
    md += line('Naive', '-', '-', '-', naive, '-', '-');
    for (const r of rows) {
      const m = r.report.metrics,
        t = r.report.timing,
        st = r.settings;
      const gn =
        st.solver === 'gn' ? (st.backtracking === false ? ', GN plain' : ', GN') : st.anderson === 0 ? ', no AA' : '';
      md +=
        st.method === 'sp'
          ? line(`SP${gn ? ` (${gn.slice(2)})` : ''}`, '-', st.spIterations, '-', m, '-', fmt(t.totalMs, 1))
          : line(`MR (FD${gn})`, r.report.keyframes.length, st.lv0, st.lv1, m, fmt(t.lv0Ms, 1), fmt(t.totalMs, 1));
    }
  }
}

// speed on a 10 s clip (ping-pong of the longest take), one thread
if (longest && !fidelityOnly) {
  const bytes10 = encodeSolverInput(pingPongInput(longest, 300));
  md +=
    `\n## Speed, native, one thread, 10 s clip (300 frames, ping-pong of ${longestTake}), +10 % / -10 %\n\n` +
    'Cold: a fresh process (preprocess, then the first solve, factorisations included; fastest of 3). ' +
    'Warm: the same solve again in that process (factorisations reused, as after a slider change).\n\n' +
    tableHeader([
      'Method',
      'Solver',
      'Bone length error (%)',
      'Cold (ms)',
      'Warm (ms)',
      'cold x MR (10,5) local-global',
    ]) +
    '\n';
  const speed = [];
  for (const [label, st] of [
    ['MR (10,5)', { method: 'mr', lv0: 10, lv1: 5 }],
    ['SP 10', { method: 'sp', spIterations: 10 }],
    ['MR (10,5)', { method: 'mr', lv0: 10, lv1: 5, solver: 'gn' }],
    ['SP 10', { method: 'sp', spIterations: 10, solver: 'gn' }],
    ['SP 10', { method: 'sp', spIterations: 10, solver: 'gn', backtracking: false }],
  ]) {
    const text = settingsText({ scale: [1.1, 0.9], threads: 1, ...st });
    const gn = st.solver === 'gn';
    const colds = [];
    let report;
    for (let i = 0; i < (gn ? 1 : 3); i++) {
      ({ report } = await runNativeEngine(bytes10, text, { quiet: true, repeat: 1 }));
      colds.push(report.timing.totalMs);
    }
    const warm = gn ? null : (await runNativeEngine(bytes10, text, { quiet: true, repeat: 4 })).report.timing.totalMs;
    speed.push({
      label,
      solver:
        st.solver === 'gn'
          ? st.backtracking === false
            ? "Gauss-Newton, plain (the paper's)"
            : 'Gauss-Newton'
          : 'local-global',
      boneErrorPct: report.metrics.boneErrorPct,
      coldMs: Math.min(...colds),
      warmMs: warm,
    });
    process.stderr.write(`10 s ${label} ${st.solver ?? 'lg'}: cold ${Math.min(...colds).toFixed(0)} ms\n`);
  }
  for (const r of speed)
    md +=
      tableRow([
        r.label,
        r.solver,
        fmt(r.boneErrorPct),
        fmt(r.coldMs, 1),
        fmt(r.warmMs, 1),
        fmt(r.coldMs / speed[0].coldMs, 1),
      ]) + '\n';
  results.push({ speed10s: speed });
}

// SP's bone error when it has spent as long as MR (10,5): its per-iteration trace, read at MR's
// time (the last iteration finished by then)
if (!fidelityOnly)
  md +=
    '\n## Equal time: MR (10,5) against SP after the same time (local-global, warm)\n\n' +
    tableHeader([
      'Take',
      'Scaling',
      'MR (10,5) ms',
      'MR bone (%)',
      'SP iterations done by then',
      'SP bone then (%)',
      "SP iterations to reach MR's bone error",
      'their ms',
    ]) +
    '\n';
for (const t of equalTime) {
  const mr = t.mr.find((m) => m.label.endsWith('kf (10,5)'));
  const sp = t.sp.lg;
  const done = sp.filter((p) => p.ms <= mr.ms);
  const reach = sp.findIndex((p) => p.boneErrorPct <= mr.boneErrorPct);
  const spThen = done.length ? fmt(done[done.length - 1].boneErrorPct, 3) : 'none';
  const cells = [t.take, `+-${Math.round(t.scaling * 100)} %`, fmt(mr.ms, 1), fmt(mr.boneErrorPct, 3), done.length];
  md += tableRow([...cells, spThen, reach >= 0 ? reach + 1 : '> 30', reach >= 0 ? fmt(sp[reach].ms, 1) : '-']) + '\n';
}

md += fidelityMarkdown(fidelity);

if (!fidelityOnly)
  md +=
    '\n## Figure 3: reconstruction error (eq. 4, m^2) against keyframe count\n\n' +
    tableHeader(['Take', 'Keyframes', 'FD', 'CS']) +
    '\n';
for (const c of figure3)
  c.fd.forEach((p, i) => {
    md += `| ${c.take} | ${p.count} | ${fmt(p.error, 4)} | ${fmt(c.cs[i].error, 4)} |\n`;
  });
fs.writeFileSync(path.join(outDir, 'paper.md'), md);
fs.writeFileSync(path.join(outDir, 'paper.json'), JSON.stringify({ results, figure3, equalTime, fidelity }, null, 1));
fs.writeFileSync(path.join(outDir, 'figure3.svg'), figure3Svg(figure3));
fs.writeFileSync(path.join(outDir, 'equal-time.svg'), equalTimeSvg(equalTime.filter((t) => t.scaling === 0.2)));
console.log(md);
console.log(`wrote ${path.relative(process.cwd(), outDir)}/paper.md, paper.json, figure3.svg, equal-time.svg`);

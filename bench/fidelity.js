// bench:paper's fidelity tables (issue #13): per take, the identity run (every scale 1) judged on
// the exported BVH read back by three.js's BVHLoader, and at +-10/15/20 % MR (10,5) and SP 10
// with the report's fidelity fields (the engine's wasm/src/solver/fidelity.h says what each is).
import fs from 'node:fs';
import { runNativeEngine } from '../bin/commands/retarget.js';
import { settingsText } from '../core/solver/solver-input.js';
import { retargetedCharacters } from '../core/solver/export-motion.js';
import { writeBVH } from '../core/formats/bvh.js';
import { bvhDeviation } from '../tests/three-bvh.js';

const fmt = (v, d = 2) => (v === null || v === undefined ? '-' : Number(v).toFixed(d));

/** The exported BVH of each character against its input file, through three.js (metres). */
export function exportIdentityDeviation(scene, input, positions, files) {
  const { characters } = retargetedCharacters(scene, input, positions, { scale: scene.characters.map(() => 1) });
  let maxM = 0,
    sum = 0;
  characters.forEach((ch, c) => {
    const original = fs.readFileSync(files[c], 'utf8');
    const d = bvhDeviation(original, writeBVH(ch), scene.characters[c].unitMeters, exportedFrameOf(scene, input, ch));
    maxM = Math.max(maxM, d.maxM);
    sum += d.meanM;
  });
  return { maxMm: 1000 * maxM, meanMm: (1000 * sum) / characters.length };
}

// File line of the input for each line of the export (the T-pose line first in both): the same
// line when the export has the input's frame count, else the solver frame's scene frame.
function exportedFrameOf(scene, input, exported) {
  const rest = exported.restFrame ? 1 : 0;
  if (exported.frameCount === scene.characters[0].frameCount) return (f) => f;
  return (f) => (f < rest ? f : rest + Math.round(input.frameMap[f - rest]));
}

export async function fidelityRows(take, files, scene, input, bytes, repeat) {
  const rows = [];
  const ones = settingsText({ scale: scene.characters.map(() => 1), threads: 1 });
  const identity = await runNativeEngine(bytes, ones, { quiet: true });
  const exported = exportIdentityDeviation(scene, input, identity.positions, files);
  const { fidelity, metrics } = identity.report;
  rows.push({ take, scaling: 0, label: 'MR (10,5)', fidelity, metrics, exported });
  const methods = [
    ['MR (10,5)', { method: 'mr', lv0: 10, lv1: 5 }],
    ['SP 10', { method: 'sp', spIterations: 10 }],
  ];
  for (const s of [0.1, 0.15, 0.2]) {
    for (const [label, st] of methods) {
      const text = settingsText({ scale: [1 + s, 1 - s], threads: 1, ...st });
      const { report } = await runNativeEngine(bytes, text, { quiet: true, repeat });
      rows.push({ take, scaling: s, label, fidelity: report.fidelity, metrics: report.metrics, naive: report.naive });
      process.stderr.write(`fidelity ${take} +-${s * 100}% ${label}: detail ${fmt(report.fidelity.detailKept, 3)}\n`);
    }
  }
  return rows;
}

const row = (cells) => `| ${cells.join(' | ')} |\n`;
const header = (cells) => row(cells) + row(cells.map(() => '---'));

export function fidelityMarkdown(rows) {
  let md =
    '\n## Fidelity (issue #13): every scale 1, exported BVH against the input (three.js BVHLoader)\n\n' +
    header([
      'Take',
      'Export max (mm)',
      'Export mean (mm)',
      'Engine max (mm)',
      'Engine mean (mm)',
      'Plant phases',
      'Input skate in plants mean / max (mm)',
      'Plant reference speed mean / max (m/s)',
    ]);
  for (const r of rows.filter((x) => x.scaling === 0)) {
    const f = r.fidelity;
    md += row([
      r.take,
      fmt(r.exported.maxMm),
      fmt(r.exported.meanMm),
      fmt(f.identityMaxMm),
      fmt(f.identityMeanMm),
      f.plantPhases,
      `${fmt(f.inputFootSlideMm, 1)} / ${fmt(f.inputFootSlideMaxMm, 1)}`,
      `${fmt(f.plantReferenceSpeedMean, 3)} / ${fmt(f.plantReferenceSpeedMax, 3)}`,
    ]);
  }
  const window = rows[0]?.fidelity.detailWindowSeconds ?? 0.2;
  md +=
    '\n## Fidelity at +-10/15/20 % (default keyframes, max gap 10)\n\n' +
    `Detail kept: high-frequency motion (trajectory minus its ${window} s moving average) kept against the naive ` +
    "retarget (1 = all). Interpolation: the result's keyframes interpolated linearly (the paper's plain Lv1 " +
    'start). Border: mean acceleration jump at Lv1 window borders / inside windows (result; the input on the ' +
    'same frames).\n\n' +
    header([
      'Take',
      'Scaling',
      'Method',
      'Detail kept',
      'Naive',
      'Interpolation',
      'Border ratio',
      'Input border ratio',
      'Foot slide max (mm)',
      'Bone error (%)',
      'Contact (mm)',
      'Naive contact (mm)',
    ]);
  for (const r of rows.filter((x) => x.scaling > 0)) {
    const f = r.fidelity,
      m = r.metrics;
    md += row([
      r.take,
      `+-${Math.round(r.scaling * 100)} %`,
      r.label,
      fmt(f.detailKept, 3),
      fmt(f.detailKeptNaive, 3),
      fmt(f.detailKeptInterpolation, 3),
      fmt(f.borderAccelerationRatio),
      fmt(f.referenceBorderAccelerationRatio),
      fmt(m.footSlideMaxMm, 1),
      fmt(m.boneErrorPct, 3),
      fmt(m.contactErrorMm, 1),
      fmt(r.naive.contactErrorMm, 1),
    ]);
  }
  return md;
}

// Numbers for the Measures panel, from the solver input and a vertex track: bone-length error
// per frame and character (eq. 5: mean |length - target| / target, in %), and the iteration
// series from the report's stats. No React here.

/** boneErrorPerCharacter(input, positions, scale[], segmentScale[]) -> Float64Array[] (per frame, %) */
export function boneErrorPerCharacter(input, positions, scale, segmentScale) {
  const C = input.characters.length, V = input.vertices, F = input.frames;
  const SEG = ['spine', 'head', 'arms', 'legs'];
  const ref = input.positions;
  const len = (p, f, a, b) => {
    const i = (f * V + a) * 3, k = (f * V + b) * 3;
    return Math.hypot(p[i] - p[k], p[i + 1] - p[k + 1], p[i + 2] - p[k + 2]);
  };
  const targets = input.bones.map((b) => len(ref, 0, b.a, b.b) * (scale?.[b.character] ?? 1) * (segmentScale?.[b.character]?.[SEG[b.segment]] ?? 1));
  const out = Array.from({ length: C }, () => new Float64Array(F));
  const counts = new Int32Array(C);
  input.bones.forEach((b, i) => { if (targets[i] > 1e-6) counts[b.character]++; });
  for (let f = 0; f < F; f++) {
    input.bones.forEach((b, i) => {
      const t = targets[i];
      if (t > 1e-6) out[b.character][f] += Math.abs(len(positions, f, b.a, b.b) - t) / t;
    });
    for (let c = 0; c < C; c++) out[c][f] *= 100 / Math.max(1, counts[c]);
  }
  return out;
}

/** Report stats -> plot series of bone error per iteration: Lv0 (or SP) and the mean of Lv1 windows. */
export function iterationSeries(report) {
  const st = report?.stats;
  if (!st) return [];
  const series = [];
  const pts = (list) => list.map((s) => [s.iteration, s.boneErrorPct]);
  if (st.sp?.length) series.push({ name: 'SP', points: pts(st.sp) });
  if (st.lv0?.length) series.push({ name: 'Lv0', points: pts(st.lv0) });
  const lv1 = (st.lv1 ?? []).filter((w) => w.length);
  if (lv1.length) {
    const n = Math.max(...lv1.map((w) => w.length));
    const mean = [];
    for (let i = 0; i < n; i++) {
      const vals = lv1.map((w) => w[i]).filter(Boolean);
      mean.push([vals[0].iteration, vals.reduce((a, s) => a + s.boneErrorPct, 0) / vals.length]);
    }
    series.push({ name: 'Lv1 (mean of windows)', points: mean });
  }
  return series;
}

/** Keyframe counts for the reconstruction-error curve of a clip with `frames` solver frames. */
export function keyframeCounts(frames) {
  const hi = Math.max(4, Math.floor(frames / 3));
  const lo = Math.max(2, Math.min(hi, Math.floor(frames / 60)));
  const counts = new Set();
  for (let i = 0; i < 8; i++) counts.add(Math.round(lo * (hi / lo) ** (i / 7)));
  return [...counts].sort((a, b) => a - b);
}

export const METRIC_ROWS = [
  ['boneErrorPct', 'Bone length error', '%', 2],
  ['jointVelocityDiff', 'Joint velocity change', '(m/s)²', 3],
  ['contactErrorMm', 'Contact distance error', 'mm', 1],
  ['penetrationMaxMm', 'Deepest penetration', 'mm', 1],
  ['penetrationFrames', 'Frames with penetration', '', 0],
  ['footSlideMm', 'Foot slide (mean)', 'mm', 1],
  ['footSlideMaxMm', 'Foot slide (max)', 'mm', 1],
  ['laplacianEnergy', 'Laplacian energy', '', 3],
];

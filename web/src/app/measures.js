// Numbers for the Measures panel from the solver's report: the iteration series from its
// stats, the keyframe counts of the reconstruction curve. (Bone error per character and frame
// comes computed in the report, boneErrorPctPerCharacterPerFrame.) No React here.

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
  // capsules are coarse: hands resting on a back already overlap in the input, so the result is
  // judged against the input's own overlap
  ['referencePenetrationMaxMm', 'Deepest penetration in the input', 'mm', 1],
  ['footSlideMm', 'Foot slide (mean)', 'mm', 1],
  ['footSlideMaxMm', 'Foot slide (max)', 'mm', 1],
  ['laplacianEnergy', 'Laplacian energy', '', 3],
];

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

// [key, label, unit, digits, what it measures]; every row is lower-is-better except the input's
// own overlap, which is the yardstick for the result's (no better/worse there).
export const METRIC_ROWS = [
  ['boneErrorPct', 'Bone length error', '%', 2, "how far bone lengths stray from the scaled skeleton's"],
  [
    'jointVelocityDiff',
    'Joint velocity change',
    '(m/s)²',
    4, // values near 0.005: 3 decimals would be one significant digit, and 0.0048 and 0.0051 the same
    "how much the joints' velocities differ from the capture's",
  ],
  ['contactErrorMm', 'Contact distance error', 'mm', 1, 'how far the distances between touching body parts drift'],
  ['penetrationMaxMm', 'Deepest penetration', 'mm', 1, "the deepest overlap of the two bodies' capsules"],
  [
    'penetrationFrames',
    'Frames with penetration',
    'frames',
    0,
    'the frames where the bodies overlap by more than 1 mm',
  ],
  // capsules are coarse: hands resting on a back already overlap in the input, so the result is
  // judged against the input's own overlap
  [
    'referencePenetrationMaxMm',
    'Deepest penetration in the input',
    'mm',
    1,
    "the deepest overlap already in the captured motion: the yardstick for the result's, not a score",
  ],
  ['footSlideMm', 'Foot slide (mean)', 'mm', 1, 'how far a planted foot slides, on average'],
  ['footSlideMaxMm', 'Foot slide (max)', 'mm', 1, 'the furthest a planted foot slides'],
  ['laplacianEnergy', 'Laplacian energy', 'm²', 3, "how much the interaction mesh's local shape is deformed"],
];
/** Rows that are a reference, not a score (not compared with naive). */
export const REFERENCE_METRICS = new Set(['referencePenetrationMaxMm']);

// The time span of an FBX take: its stack's LocalStart/LocalStop (seconds), or, where the stack
// does not say (or says an empty span), the span of the clip's keys. Shared by the capture reader
// (fbx.js) and the prop reader (prop-fbx.js) so both sample the same frames of a take.

/** takeSpan(stack, clip) -> { start, stop } in seconds (stop >= start). */
export function takeSpan(stack, clip) {
  let start = stack?.localStart ?? 0;
  let stop = stack?.localStop ?? start;
  if (!(stop > start)) {
    let lo = Infinity,
      hi = -Infinity;
    for (const t of clip?.tracks ?? [])
      if (t.times.length) {
        lo = Math.min(lo, t.times[0]);
        hi = Math.max(hi, t.times[t.times.length - 1]);
      }
    if (hi >= lo) {
      start = stack?.localStart ?? lo;
      stop = Math.max(hi, start);
    }
  }
  return { start, stop };
}

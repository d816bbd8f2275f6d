// The frames the transport can jump between: solver keyframes and posture edits, sorted and
// unique, with the neighbours of a frame. No React here.

/** keyframes: [frame], edits: [{ frame }] -> sorted unique frames */
export function markFrames(keyframes = [], edits = []) {
  return [...new Set([...keyframes, ...edits.map((e) => e.frame)])].sort((a, b) => a - b);
}

/** The last mark before `frame`, or null. */
export function previousMark(marks, frame) {
  for (let i = marks.length - 1; i >= 0; i--) if (marks[i] < frame) return marks[i];
  return null;
}

/** The first mark after `frame`, or null. */
export function nextMark(marks, frame) {
  for (const m of marks) if (m > frame) return m;
  return null;
}

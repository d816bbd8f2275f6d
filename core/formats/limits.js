// The limits every clip reader enforces, declared once so the browser, the CLI and the
// server's upload validation accept and refuse the same files. Anything outside is a
// FormatError naming the file, the line (where there is one) and the field.
//
// The defaults admit a 10-minute take at 120 fps of two CMU-sized characters in one file
// (72,000 frames x 192 channels = 13.8 M values) with room to spare, and keep the
// reader's memory to the motion itself (8 bytes a value) plus the file's bytes.

export const LIMITS = Object.freeze({
  /** Seconds per frame: 1000 fps to 1 fps. Outside this a timeline cannot be built sensibly. */
  minFrameTime: 0.001,
  maxFrameTime: 1,
  /** Frames of one clip (69 minutes at 120 fps). */
  maxFrames: 500000,
  /** Joints of one file, End Sites included. */
  maxJoints: 1000,
  /** Nesting depth of a hierarchy (real skeletons are under 30 deep). */
  maxDepth: 200,
  /** Frames x channels of one file: 400 MB as Float64. */
  maxValues: 50000000,
  /** Largest magnitude of an offset or channel value (file units or degrees); keeps the
   *  world positions and their squares finite in forward kinematics and the solver. */
  maxAbsValue: 1e6,
});

/** A readable description of the limits, for documentation and error messages. */
export function describeLimits() {
  const L = LIMITS;
  return `frame time ${L.minFrameTime}-${L.maxFrameTime} s, at most ${L.maxFrames} frames, ${L.maxJoints} joints, ` +
    `depth ${L.maxDepth}, ${L.maxValues} values, |value| <= ${L.maxAbsValue}`;
}

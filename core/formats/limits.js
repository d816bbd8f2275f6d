// The limits every clip reader enforces, declared once so the browser, the CLI and the
// server's upload validation accept and refuse the same files. Anything outside is a
// FormatError naming the file, the line (where there is one) and the field.
//
// The defaults admit a 10-minute take at 120 fps of two CMU-sized characters in one file
// (72,000 frames x 192 channels = 13.8 M values) with room to spare, and keep the
// reader's memory to the motion itself (8 bytes a value) plus the file's bytes.

import { FormatError } from './errors.js';

/**
 * The deployment setting of the frame limit: its environment variable (the CLI, the server and
 * its reader processes read it; the server tells the editor through GET /api/limits) and its
 * default. The editor and tests pass `maxFrames` to readClipFile instead.
 */
export const FRAME_LIMIT = Object.freeze({ env: 'MAX_FRAMES', default: 500000 });

export const LIMITS = Object.freeze({
  /** Seconds per frame: 1000 fps to 1 fps. Outside this a timeline cannot be built sensibly. */
  minFrameTime: 0.001,
  maxFrameTime: 1,
  /** Frames of one clip (an hour at 120 fps fits; 69 minutes): FRAME_LIMIT's default. */
  maxFrames: FRAME_LIMIT.default,
  /** Seconds of one clip: with the CLI's --fps up to 240 the solver input stays finite in size. */
  maxSeconds: 3600,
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

let fromEnv = null;

/** The frame limit a process runs with: MAX_FRAMES from its environment, else the default. */
export function frameLimitFromEnv(env = globalThis.process?.env ?? {}) {
  const raw = env[FRAME_LIMIT.env];
  if (raw === undefined || raw === '') return FRAME_LIMIT.default;
  const n = Number(raw);
  if (!Number.isInteger(n) || n < 1) {
    throw new Error(`${FRAME_LIMIT.env} must be a whole number of frames (1 or more), got ${JSON.stringify(raw)}`);
  }
  return n;
}

/** options.maxFrames (a reader's caller's), else this process's setting (read once). */
export function frameLimit(options = {}) {
  if (options.maxFrames !== undefined && options.maxFrames !== null) return options.maxFrames;
  fromEnv ??= frameLimitFromEnv();
  return fromEnv;
}

/** The words of a frame count over the limit, naming the limit and the setting that raises it. */
export function tooManyFrames(frames, max) {
  return `has ${frames} frames, more than the limit of ${max} frames (the ${FRAME_LIMIT.env} setting)`;
}

/**
 * checkCharacter(character, file, options): the same bounds on a reader's result (FBX values come
 * from three's loader, not from text this module reads), so every format is held to them.
 * Throws FormatError naming the file, the character and the field.
 */
export function checkCharacter(ch, file, options = {}) {
  const L = LIMITS;
  const maxFrames = frameLimit(options);
  const fail = (what) => {
    throw new FormatError(`${ch.name}: ${what}`, { file });
  };
  if (!(ch.frameTime >= L.minFrameTime && ch.frameTime <= L.maxFrameTime)) {
    fail(`a frame rate of ${1 / ch.frameTime} fps is outside ${1 / L.maxFrameTime}-${1 / L.minFrameTime} fps`);
  }
  if (!(ch.frameCount >= 1)) fail(`${ch.frameCount} frames: a clip needs 1 or more`);
  if (!(ch.frameCount <= maxFrames)) fail(`the motion ${tooManyFrames(ch.frameCount, maxFrames)}`);
  if (!(ch.frameCount * ch.frameTime <= L.maxSeconds)) {
    fail(`${(ch.frameCount * ch.frameTime).toFixed(0)} s of motion is more than the limit of ${L.maxSeconds} s`);
  }
  if (ch.joints.length > L.maxJoints) fail(`${ch.joints.length} joints is more than the limit of ${L.maxJoints}`);
  for (const j of ch.joints) {
    if (!j.offset.every((v) => Math.abs(v) <= L.maxAbsValue)) {
      fail(`the offset of ${j.name} (${j.offset}) is outside +-${L.maxAbsValue}`);
    }
  }
  const C = ch.channelCount,
    m = ch.motion;
  for (let k = 0; k < m.length; k++) {
    if (!(Math.abs(m[k]) <= L.maxAbsValue)) {
      const j = ch.joints.find((jt) => k % C >= jt.channelOffset && k % C < jt.channelOffset + jt.channels.length);
      const field = j ? `${j.channels[(k % C) - j.channelOffset]} of ${j.name}` : `channel ${(k % C) + 1}`;
      fail(`${field} in frame ${Math.floor(k / C) + 1} is ${m[k]}, outside +-${L.maxAbsValue}`);
    }
  }
}

/** The frames an FBX take would be sampled to, refused before any sampling buffer exists. */
export function checkSampling({ fps, frameCount, bones }, file, options = {}) {
  const L = LIMITS;
  const maxFrames = frameLimit(options);
  if (!(fps >= 1 / L.maxFrameTime && fps <= 1 / L.minFrameTime)) {
    const range = `${1 / L.maxFrameTime}-${1 / L.minFrameTime} fps`;
    throw new FormatError(`a frame rate of ${fps} fps is outside ${range}`, { file });
  }
  // the sampler keeps a world position and rotation (12 values) per bone and frame
  if (!(frameCount <= maxFrames)) throw new FormatError(`the take ${tooManyFrames(frameCount, maxFrames)}`, { file });
  if (!(frameCount <= L.maxSeconds * fps) || !(frameCount * bones * 12 <= L.maxValues)) {
    throw new FormatError(
      `the take spans ${frameCount} frames of ${bones} bones, more than the limits ` +
        `(${L.maxSeconds} s, ${L.maxValues} values)`,
      { file },
    );
  }
}

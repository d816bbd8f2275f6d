// BVH reader and writer: a pure parse from text to a scene Character and back (see
// ../scene/README.md for the Character model). No rendering, no I/O.

import { FormatError, TruncatedMotionError } from './errors.js';
import { detectUnitMeters } from '../scene/units.js';
import { LIMITS, frameLimit, tooManyFrames } from './limits.js';
import { TextScanner, strictDecimal } from './text-scan.js';

const POSITION_CHANNELS = new Set(['Xposition', 'Yposition', 'Zposition']);
const ROTATION_CHANNELS = new Set(['Xrotation', 'Yrotation', 'Zrotation']);

const SHOWN = 60; // characters of a bad word quoted in a message
const PROGRESS_FRAMES = 4096; // frames read between two onProgress calls

/** Words of the hierarchy and header, with errors that name the file, line and field. */
class Cursor {
  constructor(scan, file) {
    this.scan = scan;
    this.file = file;
  }
  error(message, line = this.scan.line) {
    return new FormatError(message, { file: this.file, line });
  }
  fail(expected, tok) {
    const found = tok ? `'${tok.s.length > SHOWN ? tok.s.slice(0, SHOWN) + '...' : tok.s}'` : 'end of file';
    throw this.error(`expected ${expected}, found ${found}`, tok ? tok.line : this.scan.line);
  }
  next(expected) {
    const tok = this.scan.word();
    if (!tok) this.fail(expected, null);
    return tok;
  }
  expect(word) {
    const tok = this.next(`'${word}'`);
    if (tok.s !== word) this.fail(`'${word}'`, tok);
    return tok;
  }
  /** A strict decimal number within [min, max]: '0x10', 'nan', '1e400' are refused by name. */
  number(field, min = -LIMITS.maxAbsValue, max = LIMITS.maxAbsValue) {
    this.scan.skipSpace();
    const line = this.scan.line;
    const w = this.scan.wordBounds();
    if (!w) this.fail(field, null);
    const v = strictDecimal(this.scan.b, w[0], w[1]);
    const tok = { s: this.scan.text(w[0], w[1]), line };
    if (Number.isNaN(v)) this.fail(`${field} (a decimal number)`, tok);
    if (!(v >= min && v <= max)) this.fail(`${field} from ${min} to ${max}`, tok);
    return v;
  }
  integer(field, max) {
    const tok = this.next(field);
    if (!/^[+]?\d+$/.test(tok.s)) this.fail(field, tok);
    const v = Number(tok.s);
    if (v > max) throw this.error(`${field} is ${tok.s}, more than the limit of ${max}`, tok.line);
    return v;
  }
}

const OFFSET_FIELDS = ['an OFFSET x value', 'an OFFSET y value', 'an OFFSET z value'];

function readOffset(cur) {
  cur.expect('OFFSET');
  return OFFSET_FIELDS.map((f) => cur.number(f));
}

/** One ROOT/JOINT header up to its channels (the '{' and what follows are the caller's). */
function readJoint(cur, joints, parent, state) {
  const nameTok = cur.next('a joint name');
  const joint = {
    name: nameTok.s,
    parent,
    offset: [0, 0, 0],
    channels: [],
    channelOffset: state.channels,
    isEndSite: false,
  };
  cur.expect('{');
  joint.offset = readOffset(cur);
  cur.expect('CHANNELS');
  const n = cur.integer('a channel count', 6);
  for (let k = 0; k < n; k++) {
    const c = cur.next('a channel name');
    if (!POSITION_CHANNELS.has(c.s) && !ROTATION_CHANNELS.has(c.s)) {
      cur.fail('a channel name (Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation)', c);
    }
    if (joint.channels.includes(c.s)) cur.fail(`each channel once (duplicate ${c.s})`, c);
    joint.channels.push(c.s);
  }
  state.channels += n;
  addJoint(cur, joints, joint, nameTok.line);
}

function addJoint(cur, joints, joint, line) {
  if (joints.length >= LIMITS.maxJoints) {
    throw cur.error(`more than ${LIMITS.maxJoints} joints (End Sites included), the limit`, line);
  }
  joints.push(joint);
}

/**
 * The hierarchy, read iteratively (a stack of open joints, not recursion) so a hostile
 * nesting depth is a clear error at LIMITS.maxDepth, never a stack overflow.
 */
function readHierarchy(cur) {
  const joints = [];
  const state = { channels: 0 };
  const open = [];
  cur.expect('HIERARCHY');
  for (;;) {
    if (open.length === 0) {
      const tok = cur.scan.word();
      if (tok && tok.s === 'ROOT') {
        readJoint(cur, joints, -1, state);
        open.push(joints.length - 1);
        continue;
      }
      if (joints.length === 0) cur.fail("'ROOT'", tok);
      if (!tok || tok.s !== 'MOTION') cur.fail("'MOTION'", tok);
      return { joints, channelCount: state.channels };
    }
    const tok = cur.next("'JOINT', 'End Site' or '}'");
    const parent = open[open.length - 1];
    if (tok.s === '}') {
      open.pop();
      continue;
    }
    if (tok.s === 'JOINT') {
      if (open.length >= LIMITS.maxDepth) {
        throw cur.error(`the hierarchy is nested deeper than ${LIMITS.maxDepth} joints, the limit`, tok.line);
      }
      readJoint(cur, joints, parent, state);
      open.push(joints.length - 1);
      continue;
    }
    if (tok.s === 'End') {
      cur.expect('Site');
      cur.expect('{');
      const offset = readOffset(cur);
      cur.expect('}');
      const end = {
        name: `${joints[parent].name}_End`,
        parent,
        offset,
        channels: [],
        channelOffset: state.channels,
        isEndSite: true,
      };
      addJoint(cur, joints, end, tok.line);
      continue;
    }
    cur.fail("'JOINT', 'End Site' or '}'", tok);
  }
}

/** Which field channel c of a frame is, for messages: 'Yrotation of Hips'. */
function channelName(joints, c) {
  for (const j of joints) {
    const k = c - j.channelOffset;
    if (k >= 0 && k < j.channels.length) return `${j.channels[k]} of ${j.name}`;
  }
  return `channel ${c + 1}`;
}

/**
 * The motion lines, one frame a line, read in place into one Float64Array: no string or
 * array per line or value, so memory is the file plus 8 bytes a value.
 */
function readMotion(cur, joints, frames, C, framesLine, onProgress, upTo = frames) {
  const { scan } = cur;
  const cut = (message, f, line) =>
    new TruncatedMotionError(message, { file: cur.file, line, intactFrames: f, frames });
  scan.skipSpace();
  const remaining = scan.b.length - scan.i;
  // each value takes at least two bytes (a digit and a separator): a count that cannot fit
  // is refused before anything is allocated, unless the lines are there and too short; fewer
  // lines than frames is a cut-off file, read up to the cut to say how much is whole
  let room = upTo;
  if (upTo * C > (remaining + 1) / 2) {
    const lines = scan.countLines();
    if (lines > upTo) throw cur.error(`Frames: ${frames}, but the motion has ${lines} frame lines`, framesLine);
    room = lines;
  }
  const values = new Float64Array(room * C);
  const b = scan.b;
  for (let f = 0; f < upTo; f++) {
    if (onProgress && f % PROGRESS_FRAMES === 0) onProgress(f / upTo);
    scan.skipSpace();
    if (scan.atEnd() || f >= room) throw cut(`Frames: ${frames}, but the motion has ${f} frame lines`, f, framesLine);
    const line = scan.line;
    for (let c = 0; c < C; c++) {
      if (scan.atLineEnd()) {
        const message = `expected ${C} values on this frame line, found ${c}`;
        scan.skipSpace();
        if (scan.atEnd()) throw cut(`${message} (the file ends there)`, f, line);
        throw cur.error(message, line);
      }
      const s = scan.i;
      let e = s;
      while (e < b.length && b[e] !== 32 && b[e] !== 9 && b[e] !== 10 && b[e] !== 13) e++;
      scan.i = e;
      const v = strictDecimal(b, s, e);
      if (!(Math.abs(v) <= LIMITS.maxAbsValue)) {
        const tok = { s: scan.text(s, e), line };
        const what = `frame ${f + 1}, channel ${c + 1} of ${C}: ${channelName(joints, c)}`;
        // a number cut in the middle by the end of the file is a cut too
        if (Number.isNaN(v) && e >= b.length) throw cut(`the last frame line stops in a value (${what})`, f, line);
        if (Number.isNaN(v)) cur.fail(`a number (${what})`, tok);
        cur.fail(`a value from -${LIMITS.maxAbsValue} to ${LIMITS.maxAbsValue} (${what})`, tok);
      }
      values[f * C + c] = v;
    }
    if (!scan.atLineEnd()) {
      let n = C;
      while (!scan.atLineEnd()) {
        scan.wordBounds();
        n++;
      }
      throw cur.error(`expected ${C} values on this frame line, found ${n}`, line);
    }
  }
  if (upTo === frames) {
    scan.skipSpace();
    if (!scan.atEnd()) throw cur.error(`Frames: ${frames}, but the motion has more frame lines (line ${scan.line} on)`);
  }
  return values;
}

/**
 * A rest (calibration T-pose) frame: every rotation a whole number of degrees, mostly zeros,
 * and clearly a different pose from the next frame. CMU conversions put one first.
 */
export function looksLikeRestFrame(joints, frame0, frame1) {
  let rot = 0,
    zeros = 0,
    integral = true,
    maxDiff = 0;
  for (const j of joints) {
    j.channels.forEach((c, k) => {
      if (!ROTATION_CHANNELS.has(c)) return;
      const v = frame0[j.channelOffset + k];
      rot++;
      if (v === 0) zeros++;
      if (v !== Math.round(v)) integral = false;
      maxDiff = Math.max(maxDiff, Math.abs(v - frame1[j.channelOffset + k]));
    });
  }
  return rot > 0 && integral && zeros >= 0.7 * rot && maxDiff > 5;
}

/**
 * parseBVH(textOrBytes, options) -> Character (bytes: a Uint8Array of UTF-8, read in place).
 * options: file (for messages and source), name (default: file name without extension),
 * keepRestFrame (default false: a detected T-pose first frame goes to restFrame),
 * unitMeters (default: detected from the skeleton's size), onProgress (fraction of the motion read, 0..1,
 * every few thousand frames: a long take's reader in a worker reports it to a progress bar), intactFrames
 * (read only that many frames, what a TruncatedMotionError offers for a cut-off file; the rest is not read).
 * Throws FormatError naming the line and what was expected; every value is bounded by LIMITS.
 */
export function parseBVH(text, options = {}) {
  const file = options.file ?? '';
  let bytes = typeof text === 'string' ? new TextEncoder().encode(text) : text;
  if (bytes instanceof ArrayBuffer) bytes = new Uint8Array(bytes);
  if (bytes[0] === 0xef && bytes[1] === 0xbb && bytes[2] === 0xbf) bytes = bytes.subarray(3);
  const cur = new Cursor(new TextScanner(bytes), file);
  const { joints, channelCount } = readHierarchy(cur);
  const framesLine = cur.expect('Frames:').line;
  const maxFrames = frameLimit(options);
  const frames = cur.integer('the frame count after Frames:', Infinity);
  if (frames > maxFrames) throw cur.error(`the motion ${tooManyFrames(frames, maxFrames)}`, framesLine);
  const ft1 = cur.next("'Frame Time:'");
  if (ft1.s !== 'Frame') cur.fail("'Frame Time:'", ft1);
  cur.expect('Time:');
  const frameTime = cur.number('a frame time in seconds', LIMITS.minFrameTime, LIMITS.maxFrameTime);
  if (channelCount === 0) throw new FormatError('the hierarchy has no channels', { file, line: 1 });
  if (frames * channelCount > LIMITS.maxValues) {
    const what = `${frames} frames of ${channelCount} channels`;
    throw cur.error(`${what} is more than the limit of ${LIMITS.maxValues} values`, framesLine);
  }
  if (frames === 0) throw cur.error('the motion has no frames');
  if (frames * frameTime > LIMITS.maxSeconds) {
    const what = `Frames: ${frames} at ${frameTime} s a frame is ${(frames * frameTime).toFixed(0)} s`;
    throw cur.error(`${what}, more than the limit of ${LIMITS.maxSeconds} s`, framesLine);
  }
  const upTo =
    Number.isInteger(options.intactFrames) && options.intactFrames > 0
      ? Math.min(frames, options.intactFrames)
      : frames;
  const values = readMotion(cur, joints, frames, channelCount, framesLine, options.onProgress, upTo);

  let motion = values;
  let frameCount = upTo;
  let restFrame = null;
  if (
    !options.keepRestFrame &&
    upTo >= 2 &&
    looksLikeRestFrame(joints, values.subarray(0, channelCount), values.subarray(channelCount, 2 * channelCount))
  ) {
    restFrame = values.slice(0, channelCount);
    motion = values.subarray(channelCount); // no copy of the whole motion
    frameCount = upTo - 1;
  }
  const name = options.name ?? (file ? file.replace(/^.*[\\/]/, '').replace(/\.[^.]*$/, '') : 'character');
  const character = {
    name,
    source: { file, format: 'bvh' },
    unitMeters: 1,
    frameTime,
    frameCount,
    channelCount,
    joints,
    motion,
    restFrame,
  };
  character.unitMeters = options.unitMeters ?? detectUnitMeters(character);
  return character;
}

/** Shortest decimal text that keeps the value to 1e-6 (degrees or file units). */
function num(v) {
  if (Object.is(v, -0) || Math.abs(v) < 5e-7) return '0';
  const s = v.toFixed(6);
  return s.replace(/\.?0+$/, '');
}

/** writeBVH(character, { includeRestFrame }) -> BVH text (LF line endings). */
export function writeBVH(character, options = {}) {
  return Array.from(bvhChunks(character, options)).join('');
}

/**
 * bvhChunks(character, { includeRestFrame, framesPerChunk }) yields the text of writeBVH in
 * pieces (the header, then framesPerChunk motion lines at a time), so a long take is written
 * to a stream or a Blob without one string of the whole file; each piece after the header
 * reports its progress through `onFrames(framesDone, frameCount)`.
 */
export function* bvhChunks(character, { includeRestFrame = true, framesPerChunk = 2048, onFrames } = {}) {
  const { joints } = character;
  const children = joints.map(() => []);
  joints.forEach((j, i) => {
    if (j.parent >= 0) children[j.parent].push(i);
  });
  const out = ['HIERARCHY'];
  const write = (i, depth) => {
    const j = joints[i];
    const pad = '\t'.repeat(depth);
    const off = `OFFSET ${j.offset.map(num).join(' ')}`;
    if (j.isEndSite) {
      out.push(`${pad}End Site`, `${pad}{`, `${pad}\t${off}`, `${pad}}`);
      return;
    }
    out.push(`${pad}${j.parent < 0 ? 'ROOT' : 'JOINT'} ${j.name}`, `${pad}{`, `${pad}\t${off}`);
    out.push(`${pad}\tCHANNELS ${j.channels.length}${j.channels.length ? ' ' + j.channels.join(' ') : ''}`);
    for (const c of children[i]) write(c, depth + 1);
    out.push(`${pad}}`);
  };
  joints.forEach((j, i) => {
    if (j.parent < 0) write(i, 0);
  });
  const rest = includeRestFrame && character.restFrame ? [character.restFrame] : [];
  const C = character.channelCount;
  out.push('MOTION', `Frames: ${character.frameCount + rest.length}`, `Frame Time: ${character.frameTime}`);
  for (const r of rest) out.push(Array.from(r, num).join(' '));
  yield out.join('\n') + '\n';
  const row = new Array(C);
  for (let f0 = 0; f0 < character.frameCount; f0 += framesPerChunk) {
    const f1 = Math.min(character.frameCount, f0 + framesPerChunk);
    const lines = [];
    for (let f = f0; f < f1; f++) {
      for (let c = 0; c < C; c++) row[c] = num(character.motion[f * C + c]);
      lines.push(row.join(' '));
    }
    yield lines.join('\n') + '\n';
    if (onFrames) onFrames(f1, character.frameCount);
  }
}

// BVH reader and writer: a pure parse from text to a scene Character and back (see
// ../scene/README.md for the Character model). No rendering, no I/O.

import { FormatError } from './errors.js';
import { detectUnitMeters } from '../scene/units.js';

const POSITION_CHANNELS = new Set(['Xposition', 'Yposition', 'Zposition']);
const ROTATION_CHANNELS = new Set(['Xrotation', 'Yrotation', 'Zrotation']);

/** Splits text into tokens that remember their 1-based line. */
function tokenize(text) {
  const tokens = [];
  const lines = text.split(/\r\n|\r|\n/);
  for (let i = 0; i < lines.length; i++) {
    const parts = lines[i].trim().split(/\s+/);
    for (const p of parts) if (p) tokens.push({ s: p, line: i + 1 });
  }
  return { tokens, lineCount: lines.length };
}

class Cursor {
  constructor(tokens, file, lastLine) { this.t = tokens; this.i = 0; this.file = file; this.lastLine = lastLine; }
  fail(expected, tok = this.t[this.i]) {
    const line = tok ? tok.line : this.lastLine;
    const found = tok ? `'${tok.s}'` : 'end of file';
    throw new FormatError(`expected ${expected}, found ${found}`, { file: this.file, line });
  }
  peek() { return this.t[this.i]; }
  next(expected) { const tok = this.t[this.i]; if (!tok) this.fail(expected); this.i++; return tok; }
  expect(word) { const tok = this.next(`'${word}'`); if (tok.s !== word) this.fail(`'${word}'`, tok); return tok; }
  number(expected) {
    const tok = this.next(expected);
    const v = Number(tok.s);
    if (!Number.isFinite(v) || tok.s === '') this.fail(expected, tok);
    return v;
  }
  integer(expected) {
    const tok = this.next(expected);
    if (!/^[+]?\d+$/.test(tok.s)) this.fail(expected, tok);
    return Number(tok.s);
  }
}

function parseJoint(cur, joints, parent, isRoot, state) {
  const nameTok = cur.next('a joint name');
  const index = joints.length;
  const joint = { name: nameTok.s, parent, offset: [0, 0, 0], channels: [], channelOffset: state.channels, isEndSite: false };
  joints.push(joint);
  cur.expect('{');
  cur.expect('OFFSET');
  joint.offset = [cur.number('an OFFSET x value'), cur.number('an OFFSET y value'), cur.number('an OFFSET z value')];
  cur.expect('CHANNELS');
  const n = cur.integer('a channel count');
  if (n > 6) cur.fail('a channel count of at most 6', cur.t[cur.i - 1]);
  for (let k = 0; k < n; k++) {
    const c = cur.next('a channel name');
    if (!POSITION_CHANNELS.has(c.s) && !ROTATION_CHANNELS.has(c.s)) {
      cur.fail('a channel name (Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation)', c);
    }
    if (joint.channels.includes(c.s)) cur.fail(`each channel once (duplicate ${c.s})`, c);
    joint.channels.push(c.s);
  }
  state.channels += n;
  for (;;) {
    const tok = cur.peek();
    if (!tok) cur.fail("'JOINT', 'End Site' or '}'");
    if (tok.s === '}') { cur.i++; break; }
    if (tok.s === 'JOINT') { cur.i++; parseJoint(cur, joints, index, false, state); continue; }
    if (tok.s === 'End') {
      cur.i++;
      cur.expect('Site');
      cur.expect('{');
      cur.expect('OFFSET');
      const offset = [cur.number('an OFFSET x value'), cur.number('an OFFSET y value'), cur.number('an OFFSET z value')];
      cur.expect('}');
      joints.push({ name: `${joint.name}_End`, parent: index, offset, channels: [], channelOffset: state.channels, isEndSite: true });
      continue;
    }
    cur.fail("'JOINT', 'End Site' or '}'", tok);
  }
  void isRoot;
}

/**
 * A rest (calibration T-pose) frame: every rotation a whole number of degrees, mostly zeros,
 * and clearly a different pose from the next frame. CMU conversions put one first.
 */
export function looksLikeRestFrame(joints, frame0, frame1) {
  let rot = 0, zeros = 0, integral = true, maxDiff = 0;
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
 * parseBVH(text, options) -> Character.
 * options: file (for messages and source), name (default: file name without extension),
 * keepRestFrame (default false: a detected T-pose first frame goes to restFrame),
 * unitMeters (default: detected from the skeleton's size).
 * Throws FormatError naming the line and what was expected.
 */
export function parseBVH(text, options = {}) {
  const file = options.file ?? '';
  if (typeof text !== 'string') text = new TextDecoder().decode(text);
  if (text.charCodeAt(0) === 0xfeff) text = text.slice(1);
  const { tokens, lineCount } = tokenize(text);
  const cur = new Cursor(tokens, file, lineCount);
  cur.expect('HIERARCHY');
  const joints = [];
  const state = { channels: 0 };
  while (cur.peek() && cur.peek().s === 'ROOT') { cur.i++; parseJoint(cur, joints, -1, true, state); }
  if (joints.length === 0) cur.fail("'ROOT'");
  cur.expect('MOTION');
  cur.expect('Frames:');
  const frames = cur.integer('the frame count after Frames:');
  const ft1 = cur.next("'Frame Time:'");
  if (ft1.s !== 'Frame') cur.fail("'Frame Time:'", ft1);
  cur.expect('Time:');
  const frameTime = cur.number('the frame time in seconds');
  if (!(frameTime > 0)) cur.fail('a positive frame time', cur.t[cur.i - 1]);
  const channelCount = state.channels;
  if (channelCount === 0) throw new FormatError('the hierarchy has no channels', { file, line: 1 });
  const values = new Float64Array(frames * channelCount);
  const firstDataIndex = cur.i;
  for (let f = 0; f < frames; f++) {
    for (let c = 0; c < channelCount; c++) {
      const tok = cur.t[cur.i];
      if (!tok) {
        throw new FormatError(`expected ${frames} frames of ${channelCount} values, the file ends in frame ${f + 1}`, { file, line: lineCount });
      }
      const v = Number(tok.s);
      if (!Number.isFinite(v)) cur.fail(`a number (frame ${f + 1}, channel ${c + 1} of ${channelCount})`, tok);
      values[f * channelCount + c] = v;
      cur.i++;
    }
    // A frame is one line in every BVH we know; a line with the wrong count is an error there.
    const startTok = cur.t[firstDataIndex + f * channelCount];
    const endTok = cur.t[cur.i - 1];
    if (startTok.line !== endTok.line && tokensOnLine(cur.t, startTok.line, firstDataIndex) !== channelCount) {
      const n = tokensOnLine(cur.t, startTok.line, firstDataIndex);
      throw new FormatError(`expected ${channelCount} values on this frame line, found ${n}`, { file, line: startTok.line });
    }
  }
  if (cur.i < cur.t.length) {
    const tok = cur.t[cur.i];
    throw new FormatError(`expected ${frames} frames (Frames: ${frames}), found more data`, { file, line: tok.line });
  }
  if (frames === 0) throw new FormatError('the motion has no frames', { file, line: lineCount });

  let motion = values;
  let frameCount = frames;
  let restFrame = null;
  if (!options.keepRestFrame && frames >= 2 &&
      looksLikeRestFrame(joints, values.subarray(0, channelCount), values.subarray(channelCount, 2 * channelCount))) {
    restFrame = values.slice(0, channelCount);
    motion = values.slice(channelCount);
    frameCount = frames - 1;
  }
  const name = options.name ?? (file ? file.replace(/^.*[\\/]/, '').replace(/\.[^.]*$/, '') : 'character');
  const character = {
    name, source: { file, format: 'bvh' }, unitMeters: 1, frameTime, frameCount, channelCount,
    joints, motion, restFrame,
  };
  character.unitMeters = options.unitMeters ?? detectUnitMeters(character);
  return character;
}

function tokensOnLine(tokens, line, from) {
  let n = 0;
  for (let i = from; i < tokens.length && tokens[i].line <= line; i++) if (tokens[i].line === line) n++;
  return n;
}

/** Shortest decimal text that keeps the value to 1e-6 (degrees or file units). */
function num(v) {
  if (Object.is(v, -0) || Math.abs(v) < 5e-7) return '0';
  const s = v.toFixed(6);
  return s.replace(/\.?0+$/, '');
}

/** writeBVH(character, { includeRestFrame }) -> BVH text (LF line endings). */
export function writeBVH(character, { includeRestFrame = true } = {}) {
  const { joints } = character;
  const children = joints.map(() => []);
  joints.forEach((j, i) => { if (j.parent >= 0) children[j.parent].push(i); });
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
  joints.forEach((j, i) => { if (j.parent < 0) write(i, 0); });
  const rest = includeRestFrame && character.restFrame ? [character.restFrame] : [];
  const C = character.channelCount;
  out.push('MOTION', `Frames: ${character.frameCount + rest.length}`, `Frame Time: ${character.frameTime}`);
  for (const r of rest) out.push(Array.from(r, num).join(' '));
  for (let f = 0; f < character.frameCount; f++) {
    const row = new Array(C);
    for (let c = 0; c < C; c++) row[c] = num(character.motion[f * C + c]);
    out.push(row.join(' '));
  }
  return out.join('\n') + '\n';
}

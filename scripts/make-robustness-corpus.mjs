#!/usr/bin/env node
// The robustness corpus of tests/robustness: hostile and careless inputs for the clip readers,
// generated (never committed) from the shared CMU takes and tests/fixtures/fbx, seeded so a
// failure is reproducible:
//
//   node scripts/make-robustness-corpus.mjs [--out DIR] [--seed N]     (default build/robustness, 1)
//
// Writes the files and manifest.json: [{ file, from, how, expect }], expect 'error' (the
// reader must refuse it with a FormatError naming the file and `reason`, a regex) or 'any'
// (a clear error or a valid scene). The cases: every defect of issue #16 by hand, then
// truncations, bit flips, huge and malformed numbers, deleted and repeated lines of real
// BVH takes, truncations and bit flips of the FBX fixtures.
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { LIMITS } from '../core/formats/limits.js';
import { cmuDir } from '../tests/data-dir.js';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const FBX_DIR = path.join(root, 'tests/fixtures/fbx');

/** mulberry32: a small seeded generator, the same sequence on every machine. */
export function rng(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

const BVH_HEAD =
  'HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\n' +
  'CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n' +
  'JOINT Chest\n{\nOFFSET 0 10 0\nCHANNELS 3 Zrotation Yrotation Xrotation\nEnd Site\n{\nOFFSET 0 5 0\n}\n}\n}\n';
const ROWS = ['0 0 0 0 0 0 0 0 0', '1 1 1 1 1 1 1 1 1'];
const small = ({ offset = '0 0 0', frames = 2, frameTime = '0.01', rows = ROWS } = {}) =>
  BVH_HEAD.replace('OFFSET 0 0 0', `OFFSET ${offset}`) +
  `MOTION\nFrames: ${frames}\nFrame Time: ${frameTime}\n${rows.join('\n')}\n`;

function deepHierarchy(depth) {
  let t = 'HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n';
  for (let d = 1; d < depth; d++) t += `JOINT J${d}\n{\nOFFSET 0 1 0\nCHANNELS 3 Zrotation Yrotation Xrotation\n`;
  return t + '}\n'.repeat(depth) + 'MOTION\nFrames: 1\nFrame Time: 0.01\n' + '0 '.repeat(3 * depth) + '\n';
}

/** The hand-made cases: each defect found by trying the product as a hostile user. */
function handCases() {
  return [
    ['frame-time-1e300.bvh', small({ frameTime: '1e300' }), /frame time in seconds from 0\.001 to 1/],
    ['frame-time-1e-300.bvh', small({ frameTime: '1e-300' }), /frame time in seconds from 0\.001 to 1/],
    ['offset-1e308.bvh', small({ offset: '1e308 0 0' }), /OFFSET x value from -1000000 to 1000000/],
    [
      'value-1e308.bvh',
      small({ rows: [ROWS[0], '1e308 1 1 1 1 1 1 1 1'] }),
      /frame 2, channel 1 of 9: Xposition of Hips/,
    ],
    ['frames-1e9.bvh', small({ frames: 1000000000 }), new RegExp(`more than the limit of ${LIMITS.maxFrames}`)],
    ['frames-too-many.bvh', small({ frames: 300000 }), /Frames: 300000, but the motion has 2 frame lines/],
    ['hex-0x10.bvh', small({ offset: '0x10 0 0' }), /a decimal number\), found '0x10'/],
    ['value-nan.bvh', small({ rows: ['0 0 0 0 0 nan 0 0 0', ROWS[1]] }), /expected a number \(frame 1, channel 6/],
    ['deep-10000.bvh', deepHierarchy(10000), new RegExp(`nested deeper than ${LIMITS.maxDepth} joints`)],
    ['short-row.bvh', small({ rows: ['0 0 0', '1 1 1 1 1 1 1 1 1'] }), /expected 9 values on this frame line, found 3/],
    ['no-frames.bvh', small({ frames: 0, rows: [] }), /the motion has no frames/],
    ['binary.bvh', Buffer.from([72, 73, 0, 1, 2, 3]), /not a text BVH file/],
    ['empty.fbx', Buffer.alloc(0), /not an FBX file/],
    ...fbxHandCases(),
  ];
}

/** The same defects in an ASCII FBX: its frame rate, its take's length, its key values. */
function fbxHandCases() {
  const text = fs.readFileSync(path.join(FBX_DIR, 'two-bone-ascii.fbx'), 'latin1');
  const edit = (from, to) => {
    if (!text.includes(from)) throw new Error(`fixture lacks ${from}`);
    return Buffer.from(text.replace(from, to), 'latin1');
  };
  const rate = (r) =>
    edit(
      '"TimeMode", "enum", "", "",11\n\t\tP: "CustomFrameRate", "double", "Number", "",-1',
      `"TimeMode", "enum", "", "",14\n\t\tP: "CustomFrameRate", "double", "Number", "",${r}`,
    );
  return [
    ['fbx-rate-1e300.fbx', rate('1e300'), /a frame rate of 1e\+300 fps is outside 1-1000 fps/],
    ['fbx-rate-1e-300.fbx', rate('1e-300'), /a frame rate of 1e-300 fps is outside 1-1000 fps/],
    [
      'fbx-take-1e6-s.fbx',
      edit('"Time", "",7697693000', '"Time", "",46186158000000000'),
      new RegExp(
        `the take has \\d+ frames, more than the limit of ${LIMITS.maxFrames} frames \\(the MAX_FRAMES setting\\)`,
      ),
    ],
    ['fbx-key-1e30.fbx', edit('a: 0,4,8,12,16', 'a: 0,4,8,12,1e30'), /in frame \d+ is .*outside \+-1000000/],
    ['fbx-key-nan.fbx', edit('a: 0,4,8,12,16', 'a: 0,4,8,12,nan'), /in frame \d+ is NaN, outside/],
  ];
}

const HUGE = ['1e308', '-1e308', '1e400', 'nan', 'inf', '0x10', '1e-300', '99999999', '1.5e6', '--1', '1e', '١٢'];

/** Mutations of one text BVH: truncations, bit flips, replaced numbers, lost or repeated lines. */
function bvhMutants(name, bytes, rand, n) {
  const text = bytes.toString('latin1');
  const out = [];
  const motionAt = text.indexOf('MOTION');
  const cuts = [0, 1, 20, motionAt - 1, motionAt + 8, motionAt + 30];
  while (cuts.length < n.cuts) cuts.push(Math.floor(rand() * bytes.length));
  for (const cut of cuts) out.push([`cut-${cut}`, bytes.subarray(0, cut)]);
  for (let k = 0; k < n.flips; k++) {
    const b = Buffer.from(bytes);
    const flips = 1 + Math.floor(rand() * 8);
    // half the flips land in the hierarchy, where a single bit breaks the most
    for (let f = 0; f < flips; f++) {
      const at = Math.floor(rand() * (k % 2 ? motionAt : b.length));
      b[at] ^= 1 << Math.floor(rand() * 8);
    }
    out.push([`flip-${k}`, b]);
  }
  const numbers = [...text.matchAll(/-?\d*\.?\d+/g)];
  for (let k = 0; k < n.numbers; k++) {
    const m = numbers[Math.floor(rand() * numbers.length)];
    const v = HUGE[k % HUGE.length];
    const mutated = text.slice(0, m.index) + v + text.slice(m.index + m[0].length);
    out.push([`number-${k}-${v}`, Buffer.from(mutated, 'latin1')]);
  }
  const lines = text.split('\n');
  for (let k = 0; k < n.lines; k++) {
    const l = lines.slice();
    const at = Math.floor(rand() * l.length);
    if (k % 2) l.splice(at, 1);
    else l.splice(at, 0, l[at]);
    out.push([`line-${k % 2 ? 'lost' : 'twice'}-${at + 1}`, Buffer.from(l.join('\n'), 'latin1')]);
  }
  return out.map(([how, b]) => ({ file: `${name.replace(/\.bvh$/, '')}.${how}.bvh`, from: name, how, bytes: b }));
}

/** Mutations of an FBX fixture: truncations and bit flips (binary and ASCII alike). */
function fbxMutants(name, bytes, rand, count) {
  const out = [];
  for (let k = 0; k < count; k++) {
    if (k % 2 === 0) {
      const cut = k === 0 ? 27 : Math.floor(rand() * bytes.length);
      out.push([`cut-${cut}`, bytes.subarray(0, cut)]);
    } else {
      const b = Buffer.from(bytes);
      const flips = 1 + Math.floor(rand() * 4);
      // the first kilobytes hold the header, GlobalSettings and the first record lengths
      const span = Math.min(b.length, k % 4 === 1 ? 4096 : b.length);
      for (let f = 0; f < flips; f++) b[Math.floor(rand() * span)] ^= 1 << Math.floor(rand() * 8);
      out.push([`flip-${k}`, b]);
    }
  }
  return out.map(([how, b]) => ({ file: `${name.replace(/\.fbx$/, '')}.${how}.fbx`, from: name, how, bytes: b }));
}

/** The source files and how many mutants of each (sized for a suite under two minutes). */
const BVH_SOURCES = [
  ['18_01.bvh', { cuts: 12, flips: 16, numbers: 24, lines: 8 }],
  ['19_05.bvh', { cuts: 8, flips: 12, numbers: 12, lines: 4 }],
  ['22_17.bvh', { cuts: 8, flips: 12, numbers: 12, lines: 4 }],
];
const FBX_SOURCES = [
  ['two-bone-ascii.fbx', 20],
  ['no-skeleton.fbx', 8],
  ['no-animation.fbx', 8],
  ['demo-lead.fbx', 16],
  ['demo-duet.fbx', 6],
];

export function makeCorpus(outDir, { seed = 1 } = {}) {
  const rand = rng(seed);
  fs.rmSync(outDir, { recursive: true, force: true });
  fs.mkdirSync(outDir, { recursive: true });
  const cases = [];
  const add = (c, expect, reason = null) => {
    fs.writeFileSync(path.join(outDir, c.file), c.bytes);
    cases.push({ file: c.file, from: c.from, how: c.how, expect, reason: reason ? reason.source : null });
  };
  for (const [file, bytes, reason] of handCases()) {
    add({ file, from: 'hand', how: file, bytes: Buffer.from(bytes) }, 'error', reason);
  }
  for (const [name, n] of BVH_SOURCES) {
    for (const c of bvhMutants(name, fs.readFileSync(path.join(cmuDir, name)), rand, n)) add(c, 'any');
  }
  for (const [name, n] of FBX_SOURCES) {
    for (const c of fbxMutants(name, fs.readFileSync(path.join(FBX_DIR, name)), rand, n)) add(c, 'any');
  }
  fs.writeFileSync(path.join(outDir, 'manifest.json'), JSON.stringify({ seed, cases }, null, 1));
  return { dir: outDir, seed, cases };
}

if (process.argv[1] && path.resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const arg = (k, d) => {
    const i = process.argv.indexOf(`--${k}`);
    return i > 0 ? process.argv[i + 1] : d;
  };
  const out = path.resolve(arg('out', path.join(root, 'build/robustness')));
  const { dir, cases } = makeCorpus(out, { seed: Number(arg('seed', 1)) });
  console.log(`${cases.length} cases in ${dir}`);
}

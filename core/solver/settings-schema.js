// The solver's settings, declared once. Everything else reads this table:
//   - the engine's C++: scripts/gen-engine-headers.mjs writes build/*/generated/settings_defaults.h (the
//     defaults of struct Settings, wasm/src/solver/types.h) and settings_table.inc (the key=value
//     parser and the report's echo, wasm/src/api/solver_codec.cpp) at build time (CMake runs it);
//   - settingsText (core/solver/solver-input.js), the text the engines read;
//   - the CLI's options and --help (bin/commands/solver-options.js) and batch recipes;
//   - the editor's defaults (core/editor/document.js) and controls (web/src/ui/SolverPanel.jsx).
// tests/cross/settings-schema.test.js fails if the engine's defaults or echo drift from here.
// How to add a setting: core/solver/README.md.
//
// An entry: key (the settings text's key and the report's), type ('int' | 'number' | 'bool' |
// 'choice'), default, min/max (int, number), choices ({ word: label }: choice), unit, help (one
// line, --help and tooltips), cpp (the Settings field; for a choice also enum: { word: C++ value }),
// js (the settings object's field when not the key: 'weights.bone'), cli ({ name, ... } when `duet retarget` takes
// it; defaultText for --help, callerDefault: the command picks it), ui ({ label, ... } when the editor shows it;
// ui.default: the editor's starting value where it differs from the engine's). The weights: settings-weights.js.
// SPDX-License-Identifier: GPL-3.0-or-later

import { WEIGHT_SETTINGS } from './settings-weights.js';

/** Frames a posture edit fades in and out over (the editor's new edits, the engine's default). */
export const EDIT_FADE_FRAMES = 10;

export const SETTINGS = [
  {
    key: 'method',
    type: 'choice',
    default: 'mr',
    help: 'multiresolution (keyframes, then windows) or one spacetime problem',
    choices: { mr: 'Multiresolution (MR)', sp: 'Spacetime (SP)' },
    cpp: { field: 'method', enum: { mr: 'Method::MR', sp: 'Method::SP' } },
    cli: { name: 'method' },
    ui: { label: 'Method', hint: 'MR solves keyframes first, then windows between them; SP the whole clip at once' },
  },
  {
    key: 'solver',
    type: 'choice',
    default: 'lg',
    help: "local-global iterations or Gauss-Newton (the paper's, slower)",
    choices: { lg: 'Local-global (fast)', gn: 'Gauss-Newton (precise, 10-50x slower)' },
    cpp: { field: 'solver', enum: { lg: 'Solver::LocalGlobal', gn: 'Solver::GaussNewton' } },
    cli: { name: 'solver' },
    ui: { label: 'Solver', hint: 'Local-global is fast; Gauss-Newton reaches lower errors, slowly' },
  },
  {
    key: 'backtracking',
    type: 'bool',
    default: true,
    cpp: 'backtracking',
    help: "Gauss-Newton: halve steps that raise the objective (off: the paper's plain iteration)",
  },
  {
    key: 'anderson',
    type: 'int',
    default: 5,
    min: 0,
    max: 50,
    unit: 'iterates',
    cpp: 'anderson',
    help: 'local-global: Anderson acceleration over this many past iterates (0: off)',
  },
  {
    key: 'spIterations',
    type: 'int',
    default: 10,
    min: 0,
    max: 1000,
    unit: 'iterations',
    cpp: 'spIterations',
    help: 'SP iterations',
    cli: { name: 'iterations' },
    ui: { label: 'SP iterations', max: 200, hint: 'Iterations on the whole clip' },
  },
  {
    key: 'lv0',
    type: 'int',
    default: 10,
    min: 0,
    max: 1000,
    unit: 'iterations',
    cpp: 'lv0Iterations',
    help: 'MR iterations on the keyframes (Lv0)',
    cli: { name: 'lv0' },
    ui: { label: 'Lv0 iterations', max: 200, hint: 'Iterations on the keyframes (the coarse level)' },
  },
  {
    key: 'lv1',
    type: 'int',
    default: 5,
    min: 0,
    max: 1000,
    unit: 'iterations',
    cpp: 'lv1Iterations',
    help: 'MR iterations per window between keyframes (Lv1)',
    cli: { name: 'lv1' },
    ui: { label: 'Lv1 iterations', max: 200, hint: 'Iterations on each window between keyframes' },
  },
  {
    key: 'boneErrorBar',
    type: 'number',
    default: 0.02,
    min: 0,
    max: 1,
    unit: 'share of the scale change',
    cpp: 'boneErrorBar',
    help:
      'MR: the bone error bar, this share of the largest bone scale change (0.02: 0.2 % at +-10 %, 0.4 % at +-20 %, ' +
      'the goal of issue #13): Lv0 chunks above it run on to lv0Max, windows above it are polished ' +
      '(polishIterations); 0: none',
  },
  {
    key: 'lv0Max',
    type: 'int',
    // 20 -> 30 with boneWeightAboveBar: room for a third stage (x8), which the embrace at 0.8 / 1 and
    // 1.2 / 0.85 needs; a chunk below the bar stops at lv0 (every CMU take), at 1.2 / 1 at 20 (BENCHMARKS.md)
    default: 30,
    min: 0,
    max: 1000,
    unit: 'iterations',
    cpp: 'lv0MaxIterations',
    help: 'MR: Lv0 chunks whose keyframes are above the bone error bar after lv0 iterations run on to this many',
  },
  {
    key: 'boneWeightAboveBar',
    type: 'number',
    default: 2,
    min: 1,
    max: 100,
    unit: 'factor',
    cpp: 'boneWeightAboveBar',
    help:
      'MR: an Lv0 chunk above the bone error bar after lv0 iterations runs on in stages of 5 iterations up to ' +
      'lv0Max, each with the bone weight times this once more, until below the bar; its Lv1 windows take its last ' +
      'weight ' +
      '(tight contacts; 1: the same weight throughout)',
  },
  {
    key: 'polishIterations',
    type: 'int',
    default: 0,
    min: 0,
    max: 100,
    unit: 'iterations',
    cpp: 'polishIterations',
    help:
      'MR: Gauss-Newton iterations on each Lv1 window above the bone error bar ' +
      '(0: off, the default: it costs 3-8x)',
  },
  {
    key: 'separationIterations',
    type: 'int',
    default: 0,
    min: 0,
    max: 100,
    unit: 'iterations',
    cpp: 'separationIterations',
    help:
      'MR: iterations on the frames whose capsules of different characters still overlap deeper than the ' +
      'collision term allows, at the separation weight (0: off; solves onto rigs of other proportions: 30)',
    cli: { name: 'separation' },
  },
  {
    key: 'morphFraction',
    type: 'number',
    default: 0,
    min: 0,
    max: 1,
    unit: 'share',
    cpp: 'morphFraction',
    help: 'share of iterations over which bone targets grow from the reference',
    cli: { name: 'morph' },
  },
  {
    key: 'keyframeMethod',
    type: 'choice',
    default: 'fd',
    help: 'frame decimation or curve simplification',
    choices: { fd: 'Frame decimation (FD)', cs: 'Curve simplification (CS)' },
    cpp: {
      field: 'keyframeMethod',
      enum: { fd: 'KeyframeMethod::FrameDecimation', cs: 'KeyframeMethod::CurveSimplification' },
    },
    cli: { name: 'keyframe-method' },
    ui: {
      label: 'Keyframe method',
      hint: 'How keyframes are picked: every few frames (FD) or where the motion turns (CS)',
    },
  },
  {
    key: 'keyframes',
    type: 'int',
    default: 0,
    min: 0,
    max: 1000000,
    unit: 'keyframes',
    cpp: 'keyframeCount',
    help: 'keyframe count (0: as few as the maximum gap allows)',
    cli: { name: 'keyframes', min: 2, help: 'keyframe count', defaultText: 'none: --max-gap decides' },
    ui: { label: 'Keyframe count', min: 2, max: 2000, default: 20, hint: 'More keyframes: slower Lv0, closer result' },
  },
  {
    key: 'maxGap',
    type: 'int',
    default: 10,
    min: 1,
    max: 1000000,
    unit: 'frames',
    cpp: 'maxGap',
    help: 'the widest gap between keyframes',
    cli: { name: 'max-gap' },
    ui: { label: 'Maximum gap (frames)', max: 200, hint: 'Frames between keyframes at most' },
  },
  {
    key: 'lv0Chunk',
    type: 'int',
    default: 40,
    min: 1,
    max: 1000000,
    unit: 'keyframes',
    cpp: 'lv0Chunk',
    help:
      'Lv0 of a long take in chunks of about this many keyframes ' +
      '(a take of at most lv0Chunk + 2 lv0Overlap is one problem)',
  },
  {
    key: 'lv0Overlap',
    type: 'int',
    default: 10,
    min: 0,
    max: 1000,
    unit: 'keyframes',
    cpp: 'lv0Overlap',
    // tuned on the 60 s take: overlap 6 left 17.9 mm max against one problem, 16 left 3.5 mm (wasm/BENCHMARKS.md)
    help: 'keyframes of context on each side of an Lv0 chunk',
  },
  {
    key: 'collisions',
    type: 'bool',
    default: true,
    cpp: 'collisions',
    help: 'capsule collisions between the bodies',
    cli: { name: 'no-collisions', negate: true, help: 'switch capsule collisions off' },
    ui: { label: 'Collisions', hint: 'keep the bodies from passing through each other' },
  },
  {
    key: 'balance',
    type: 'bool',
    default: false,
    cpp: 'balance',
    help: 'keep each centre of gravity over its support polygon',
    cli: { name: 'balance' },
    ui: { label: 'Balance constraint', hint: 'keep each centre of gravity over its feet' },
  },
  {
    key: 'cleanFootSkate',
    type: 'bool',
    default: false,
    cpp: 'cleanFootSkate',
    help:
      "hold planted feet still at their phase's mean " +
      "(removes the input's own foot skate; off: they follow the scaled input)",
    cli: {
      name: 'clean-foot-skate',
      help: "hold planted feet still at their phase's mean (removes the input's own skate)",
    },
    ui: {
      label: 'Clean foot skate',
      hint: "planted feet held still, the input's own skate removed (off: feet follow the input)",
    },
  },
  {
    key: 'rotationInvariant',
    type: 'bool',
    default: true,
    cpp: 'rotationInvariant',
    help: "Laplacian targets follow each neighbourhood's fitted rotation",
  },
  {
    key: 'traceEnergy',
    type: 'bool',
    default: false,
    cpp: 'traceEnergy',
    help: 'the objective after every iteration (else after the last only)',
  },
  {
    key: 'threads',
    type: 'int',
    default: 1,
    min: 1,
    max: 256,
    unit: 'threads',
    cpp: 'threads',
    help: 'Lv1 worker threads',
    cli: { name: 'threads', defaultText: 'all cores', callerDefault: true },
  },
  {
    key: 'playhead',
    type: 'int',
    default: 0,
    min: 0,
    max: 100000000,
    unit: 'frame',
    cpp: 'playhead',
    help: 'Lv1 windows are scheduled from this frame, in playback order',
  },
  ...WEIGHT_SETTINGS,
];

/**
 * The settings whose values are lists, parsed by hand on both sides (solver_codec.cpp and
 * settingsText); declared here for --help and the README. Their defaults: scale 1, segment 1.
 */
export const LIST_SETTINGS = [
  { key: 'scale', help: 'per character, uniform scale: one value per character', js: 'scale' },
  { key: 'segmentScale', help: 'character,spine,head,arms,legs: per-segment scale (repeatable)', js: 'segmentScale' },
  {
    key: 'edit',
    help: `vertex,frame,x,y,z,fadeIn,fadeOut[,weight]: a posture edit (fades default ${EDIT_FADE_FRAMES})`,
    js: 'edits',
  },
  {
    key: 'pin',
    help:
      'a,b,from,to,fadeIn,fadeOut[,weight[,distance]]: hold vertices a and b at their captured distance (scaled, ' +
      'or distance metres) over frames from-to (wasm/src/solver/terms/pin_contact_term.h)',
    js: 'pins',
    // `duet retarget --pin` (bin/commands/pins.js reads the joints' names into vertices)
    cli: {
      name: 'pin',
      arg: 'A:JOINT,B:JOINT,FROM-TO[,FADE]',
      help:
        `hold joint JOINT of character A (index or name) at its captured distance (scaled) from B's over ` +
        `solver frames FROM-TO, fading over FADE frames (default ${EDIT_FADE_FRAMES}) outside; repeatable`,
    },
  },
];

export const SETTING = Object.fromEntries(SETTINGS.map((s) => [s.key, s]));

/** A setting's value in a settings object (s.lv0, s.weights.bone). */
export function readSetting(settings, entry) {
  const path = (entry.js ?? entry.key).split('.');
  let v = settings;
  for (const p of path) v = v?.[p];
  return v;
}

/** The engine's defaults as a settings object (what an empty settings text solves with). */
export function defaultSettings() {
  const out = {};
  for (const s of SETTINGS) {
    const path = (s.js ?? s.key).split('.');
    let o = out;
    for (const p of path.slice(0, -1)) o = o[p] ??= {};
    o[path[path.length - 1]] = s.default;
  }
  return out;
}

/** The value as the settings text writes it (booleans as 0/1); throws naming the setting when it is out of range. */
export function settingValueText(entry, v) {
  if (entry.type === 'bool') {
    if (typeof v !== 'boolean' && v !== 0 && v !== 1) throw new Error(`setting '${entry.key}' must be true or false`);
    return v ? '1' : '0';
  }
  if (entry.type === 'choice') {
    if (!(v in entry.choices))
      throw new Error(`setting '${entry.key}' must be ${Object.keys(entry.choices).join(' or ')}`);
    return String(v);
  }
  const n = Number(v);
  if (!Number.isFinite(n) || n < entry.min || n > entry.max || (entry.type === 'int' && !Number.isInteger(n))) {
    const kind = entry.type === 'int' ? 'a whole number' : 'a number';
    throw new Error(`setting '${entry.key}' must be ${kind} from ${entry.min} to ${entry.max} (got ${v})`);
  }
  return String(n);
}

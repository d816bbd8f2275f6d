// Scene -> the solver's input arrays (and their binary form, wasm/src/api/solver_codec.h):
// merged vertices of all characters, bones with segment class, capsule radius and mass,
// roots and feet, the floor height, resampled to the solver's frame rate.

import { sceneVertices } from '../scene/vertices.js';
import { SEGMENTS, boneKind, findFeet } from './body-model.js';
import { rigLengthTargets } from '../rig/lengths.js';
import { meshRadii } from '../rig/radii.js';

/** Reference height used for the radii in body-model.js. */
const ADULT_HEIGHT_M = 1.75;

/**
 * buildSolverInput(scene, { fps, start, end, targets }) -> { frames, vertices, fps, positions,
 *   vertexCharacter, bones, characters, floorY, frameMap, vertexInfo, lengthTargets }.
 * frameMap[i] is the scene frame (fractional when resampled) of solver frame i.
 * targets[c] = { rig, targetToSource } retargets character c onto a user's rig (core/rig): each
 * bone gets lengthScale = the rig's length / the capture's (1 without a target; the settings'
 * scale and segmentScale multiply on top in the solver) and a radius from the rig's skin
 * (rig/radii.js), else the body model's scaled with the rig's height.
 * lengthTargets[c] is rigLengthTargets' result (or null), for the report.
 */
export function buildSolverInput(scene, { fps = scene.fps, start = 0, end = scene.frameCount - 1, targets = [] } = {}) {
  const v = sceneVertices(scene);
  const step = scene.fps / fps;
  const frameMap = [];
  for (let t = start; t <= end + 1e-9; t += step) frameMap.push(t);
  const frames = frameMap.length;
  const positions = new Float64Array(frames * v.count * 3);
  const a = new Float64Array(3 * v.count), b = new Float64Array(3 * v.count);
  frameMap.forEach((t, i) => {
    const f0 = Math.floor(t), f1 = Math.min(f0 + 1, scene.frameCount - 1), w = t - f0;
    v.positionsAt(f0, a);
    if (w > 1e-9) {
      v.positionsAt(f1, b);
      for (let k = 0; k < a.length; k++) positions[i * a.length + k] = a[k] * (1 - w) + b[k] * w;
    } else {
      positions.set(a, i * a.length);
    }
  });
  // floor: the 2nd percentile of each frame's lowest point
  const lows = [];
  for (let i = 0; i < frames; i++) {
    let lo = Infinity;
    for (let k = 0; k < v.count; k++) lo = Math.min(lo, positions[(i * v.count + k) * 3 + 1]);
    lows.push(lo);
  }
  lows.sort((x, y) => x - y);
  const floorY = lows[Math.floor(0.02 * (lows.length - 1))];

  const characters = scene.characters.map((ch, c) => {
    const map = v.jointToVertex[c];
    // character height from its first frame, for radius scaling
    let lo = Infinity, hi = -Infinity;
    for (let k = v.firstVertex[c]; k < v.firstVertex[c + 1]; k++) { lo = Math.min(lo, positions[k * 3 + 1]); hi = Math.max(hi, positions[k * 3 + 1]); }
    const size = Math.max(0.5, hi - lo) / ADULT_HEIGHT_M;
    return {
      root: map[0],
      feet: findFeet(ch.joints).map((f) => ({ ankle: map[f.ankle], toe: f.toe >= 0 ? map[f.toe] : -1 })),
      size,
    };
  });
  const lengthTargets = scene.characters.map((ch, c) => {
    if (!targets[c]) return null;
    const lt = rigLengthTargets(ch, v.jointToVertex[c], targets[c].rig, targets[c].targetToSource);
    return { ...lt, radii: meshRadii(targets[c].rig, targets[c].targetToSource, lt.segments) };
  });
  const bones = v.bones.map((bone) => {
    const kind = boneKind(scene.characters[bone.character].joints, bone.joint);
    const lt = lengthTargets[bone.character];
    // a rig's skin gives the radius where it covers the bone; else the body model's, scaled
    const skin = lt ? lt.radii[lt.segmentOfJoint.get(bone.joint)] : null;
    const radius = skin ?? kind.radius * characters[bone.character].size * (lt ? lt.heightRatio : 1);
    return {
      a: bone.a, b: bone.b, character: bone.character, joint: bone.joint, segment: SEGMENTS.indexOf(kind.segment), radius,
      mass: kind.mass, lengthScale: lt ? lt.scaleOfJoint[bone.joint] : 1,
    };
  });
  return {
    frames, vertices: v.count, fps, positions, vertexCharacter: v.characterOf, bones,
    characters: characters.map(({ root, feet }) => ({ root, feet })), floorY, frameMap,
    vertexInfo: v, lengthTargets,
  };
}

/** The scene buffer of wasm/src/api/solver_codec.h. */
export function encodeSolverInput(input) {
  const C = input.characters.length, B = input.bones.length, V = input.vertices;
  const feet = input.characters.reduce((n, c) => n + c.feet.length, 0);
  const size = 8 + 16 + 16 + input.positions.length * 8 + V * 4 + B * (16 + 24) + C * 8 + feet * 8;
  const buf = new ArrayBuffer(size);
  const dv = new DataView(buf);
  let o = 0;
  for (const ch of 'DUETSCN2') dv.setUint8(o++, ch.charCodeAt(0));
  const i32 = (x) => { dv.setInt32(o, x, true); o += 4; };
  const f64 = (x) => { dv.setFloat64(o, x, true); o += 8; };
  i32(input.frames); i32(V); i32(C); i32(B);
  f64(input.fps); f64(input.floorY);
  new Float64Array(buf, o, input.positions.length).set(input.positions); // o is a multiple of 8 here
  o += input.positions.length * 8;
  for (let k = 0; k < V; k++) i32(input.vertexCharacter[k]);
  // lengthScale: the target rig's rest length / the capture's (own characters); 1 = the capture's
  for (const b of input.bones) {
    i32(b.a); i32(b.b); i32(b.character); i32(b.segment); f64(b.radius); f64(b.mass); f64(b.lengthScale ?? 1);
  }
  for (const c of input.characters) { i32(c.root); i32(c.feet.length); for (const f of c.feet) { i32(f.ankle); i32(f.toe); } }
  if (o !== size) throw new Error(`scene buffer size mismatch (${o} != ${size})`);
  return new Uint8Array(buf);
}

/** Settings object -> the key=value text of parseSettings (wasm/src/api/solver_codec.cpp). */
export function settingsText(s) {
  const lines = [];
  const put = (k, v) => { if (v !== undefined && v !== null) lines.push(`${k}=${v}`); };
  put('method', s.method);
  put('solver', s.solver);
  put('anderson', s.anderson);
  if (s.backtracking !== undefined) put('backtracking', s.backtracking ? 1 : 0);
  if (s.scale) put('scale', s.scale.join(','));
  (s.segmentScale ?? []).forEach((seg, c) => { if (seg) put('segmentScale', [c, seg.spine ?? 1, seg.head ?? 1, seg.arms ?? 1, seg.legs ?? 1].join(',')); });
  put('spIterations', s.spIterations);
  put('lv0', s.lv0);
  put('lv1', s.lv1);
  put('morphFraction', s.morphFraction);
  put('keyframeMethod', s.keyframeMethod);
  put('keyframes', s.keyframes);
  put('maxGap', s.maxGap);
  put('lv0Chunk', s.lv0Chunk);
  put('lv0Overlap', s.lv0Overlap);
  if (s.collisions !== undefined) put('collisions', s.collisions ? 1 : 0);
  if (s.balance !== undefined) put('balance', s.balance ? 1 : 0);
  if (s.cleanFootSkate) put('cleanFootSkate', 1);
  put('threads', s.threads);
  put('playhead', s.playhead);
  for (const [k, v] of Object.entries(s.weights ?? {})) put(`w.${k}`, v);
  for (const e of s.edits ?? []) put('edit', [e.vertex, e.frame, ...e.target, e.fadeIn ?? 10, e.fadeOut ?? 10, e.weight ?? 0].join(','));
  return lines.join('\n') + '\n';
}

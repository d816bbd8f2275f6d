// Scene -> the solver's input arrays (and their binary form, wasm/src/api/solver_codec.h):
// merged vertices of all characters, bones with segment class, capsule radius and mass,
// roots and feet, the floor height, resampled to the solver's frame rate.

import { sceneVertices } from '../scene/vertices.js';
import { SEGMENTS, boneKind, findFeet } from './body-model.js';
import { rigLengthTargets } from '../rig/lengths.js';
import { meshRadii } from '../rig/radii.js';
import { rigShapeClusters } from '../rig/shape.js';
import { EDIT_FADE_FRAMES, SETTINGS, readSetting, settingValueText } from './settings-schema.js';
import { SCENE_MAGIC, SCENE_SECTIONS, writeSceneSection } from './scene-codec.js';
import { propPoints, propPoseAt, transformPoints } from '../scene/prop.js';

/** Reference height used for the radii in body-model.js. */
const ADULT_HEIGHT_M = 1.75;

/**
 * buildSolverInput(scene, { fps, start, end, targets }) -> { frames, vertices, fps, positions,
 *   vertexCharacter, bones, characters, floorY, frameMap, vertexInfo, lengthTargets }.
 * frameMap[i] is the scene frame (fractional when resampled) of solver frame i.
 * targets[c] = { rig, targetToSource } retargets character c onto a user's rig (core/rig): each
 * bone gets lengthScale = the rig's length / the capture's (1 without a target; the settings'
 * scale and segmentScale multiply on top in the solver) and a radius from the rig's skin
 * (rig/radii.js), else the body model's scaled with the rig's height; captureRadius is the body
 * model's radius at the capture's own size (the input's capsules, for the report's measures).
 * lengthTargets[c] is rigLengthTargets' result (or null), for the report.
 */
export function buildSolverInput(scene, { fps = scene.fps, start = 0, end = scene.frameCount - 1, targets = [] } = {}) {
  const v = sceneVertices(scene);
  const step = scene.fps / fps;
  const frameMap = [];
  for (let t = start; t <= end + 1e-9; t += step) frameMap.push(t);
  const frames = frameMap.length;
  const props = propVertices(scene, v.count);
  const bodyCount = v.count,
    count = v.count + props.count;
  const positions = new Float64Array(frames * count * 3);
  const a = new Float64Array(3 * v.count),
    b = new Float64Array(3 * v.count);
  frameMap.forEach((t, i) => {
    const f0 = Math.floor(t),
      f1 = Math.min(f0 + 1, scene.frameCount - 1),
      w = t - f0;
    v.positionsAt(f0, a);
    if (w > 1e-9) {
      v.positionsAt(f1, b);
      for (let k = 0; k < a.length; k++) positions[i * count * 3 + k] = a[k] * (1 - w) + b[k] * w;
    } else {
      positions.set(a, i * count * 3);
    }
    props.positionsAt(t, positions.subarray((i * count + bodyCount) * 3, (i + 1) * count * 3));
  });
  // floor: the 2nd percentile of each frame's lowest point
  const lows = [];
  for (let i = 0; i < frames; i++) {
    let lo = Infinity;
    for (let k = 0; k < bodyCount; k++) lo = Math.min(lo, positions[(i * count + k) * 3 + 1]);
    lows.push(lo);
  }
  lows.sort((x, y) => x - y);
  const floorY = lows[Math.floor(0.02 * (lows.length - 1))];

  const characters = scene.characters.map((ch, c) => {
    const map = v.jointToVertex[c];
    // character height from its first frame, for radius scaling
    let lo = Infinity,
      hi = -Infinity;
    for (let k = v.firstVertex[c]; k < v.firstVertex[c + 1]; k++) {
      lo = Math.min(lo, positions[k * 3 + 1]);
      hi = Math.max(hi, positions[k * 3 + 1]);
    }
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
    const captureRadius = kind.radius * characters[bone.character].size;
    const radius = skin ?? captureRadius * (lt ? lt.heightRatio : 1);
    return {
      a: bone.a,
      b: bone.b,
      character: bone.character,
      joint: bone.joint,
      segment: SEGMENTS.indexOf(kind.segment),
      radius,
      captureRadius, // the capture's own capsule (the input's interaction is measured with it; section CRAD)
      mass: kind.mass,
      lengthScale: lt ? lt.scaleOfJoint[bone.joint] : 1,
    };
  });
  // the rigs' rigid shapes (rig/shape.js), for the solver's rig shape term
  const shapeClusters = scene.characters.flatMap((ch, c) =>
    !targets[c]
      ? []
      : rigShapeClusters(
          ch,
          v.jointToVertex[c],
          targets[c].rig,
          targets[c].targetToSource,
          bones.filter((b) => b.character === c),
        ).map((cl) => ({ character: c, ...cl })),
  );
  const C = scene.characters.length;
  const vertexCharacter = new Int32Array(count);
  vertexCharacter.set(v.characterOf);
  props.list.forEach((p, k) => vertexCharacter.fill(C + k, p.first, p.first + p.points.length));
  return {
    frames,
    vertices: count,
    fps,
    positions,
    vertexCharacter,
    bones,
    characters: characters
      .map(({ root, feet }) => ({ root, feet }))
      .concat(props.list.map((p) => ({ root: p.first, feet: [] }))),
    floorY,
    frameMap,
    vertexInfo: v,
    lengthTargets,
    bodyVertices: bodyCount,
    props: props.list.map((p, k) => ({ ...p, character: C + k })),
    shapeClusters,
  };
}

/**
 * The props' sample points (core/scene/prop.js propPoints) after the bodies' vertices: list[k] = {
 * first, fixed, scaleWith (-1: none), points (vertex indices, the box corners first), hull (planes
 * a . s <= b in box fractions, 4 numbers each; empty: the box), prop }; positionsAt(t, out) writes
 * every prop's points at scene frame t.
 */
export function propVertices(scene, base) {
  const props = scene.props ?? [];
  const local = props.map((p) => propPoints(p));
  const starts = [];
  let count = 0;
  for (const l of local) {
    starts.push(count);
    count += l.length / 3;
  }
  const list = props.map((prop, k) => {
    const first = base + starts[k];
    const scaleWith = prop.kind === 'moving' && Number.isInteger(prop.scaleWith) ? prop.scaleWith : -1;
    return {
      first,
      fixed: prop.kind === 'fixed',
      scaleWith,
      points: Array.from({ length: local[k].length / 3 }, (_, i) => first + i),
      hull: Array.from(prop.hull ?? []),
      prop,
    };
  });
  const positionsAt = (t, out) =>
    props.forEach((p, k) =>
      transformPoints(propPoseAt(p, t), local[k], out.subarray(starts[k] * 3, starts[k] * 3 + local[k].length)),
    );
  return { list, count, positionsAt };
}

/** The scene buffer, in the layout of scene-codec.js (SCENE_LAYOUT; the engine's decodeScene reads it). */
export function encodeSolverInput(input) {
  const C = input.characters.length,
    B = input.bones.length,
    V = input.vertices;
  const feet = input.characters.reduce((n, c) => n + c.feet.length, 0);
  // the optional sections (SCENE_SECTIONS), each written by walking its declaration
  const sections = SCENE_SECTIONS.map((section) => writeSceneSection(section, input)).filter(Boolean);
  const sectionBytes = sections.reduce((n, bytes) => n + bytes.length, 0);
  const size = 8 + 16 + 16 + input.positions.length * 8 + V * 4 + B * (16 + 24) + C * 8 + feet * 8 + sectionBytes;
  const buf = new ArrayBuffer(size);
  const dv = new DataView(buf);
  let o = 0;
  for (const ch of SCENE_MAGIC) dv.setUint8(o++, ch.charCodeAt(0));
  const i32 = (x) => {
    dv.setInt32(o, x, true);
    o += 4;
  };
  const f64 = (x) => {
    dv.setFloat64(o, x, true);
    o += 8;
  };
  i32(input.frames);
  i32(V);
  i32(C);
  i32(B);
  f64(input.fps);
  f64(input.floorY);
  new Float64Array(buf, o, input.positions.length).set(input.positions); // o is a multiple of 8 here
  o += input.positions.length * 8;
  for (let k = 0; k < V; k++) i32(input.vertexCharacter[k]);
  // lengthScale: the target rig's rest length / the capture's (own characters); 1 = the capture's
  for (const b of input.bones) {
    i32(b.a);
    i32(b.b);
    i32(b.character);
    i32(b.segment);
    f64(b.radius);
    f64(b.mass);
    f64(b.lengthScale ?? 1);
  }
  for (const c of input.characters) {
    i32(c.root);
    i32(c.feet.length);
    for (const f of c.feet) {
      i32(f.ankle);
      i32(f.toe);
    }
  }
  for (const bytes of sections) {
    new Uint8Array(buf, o, bytes.length).set(bytes);
    o += bytes.length;
  }
  if (o !== size) throw new Error(`scene buffer size mismatch (${o} != ${size})`);
  return new Uint8Array(buf);
}

/**
 * Settings object -> the key=value text of parseSettings (wasm/src/api/solver_codec.cpp): the
 * scalar settings of core/solver/settings-schema.js by their field (s.lv0, s.weights.bone; a value
 * left out is the engine's default, one out of range throws naming it), then the list settings.
 */
export function settingsText(s) {
  const lines = [];
  for (const entry of SETTINGS) {
    const v = readSetting(s, entry);
    if (v !== undefined && v !== null) lines.push(`${entry.key}=${settingValueText(entry, v)}`);
  }
  if (s.scale) lines.push(`scale=${s.scale.join(',')}`);
  (s.segmentScale ?? []).forEach((seg, c) => {
    if (seg) lines.push(`segmentScale=${[c, seg.spine ?? 1, seg.head ?? 1, seg.arms ?? 1, seg.legs ?? 1].join(',')}`);
  });
  for (const e of s.edits ?? []) {
    const fade = [e.fadeIn ?? EDIT_FADE_FRAMES, e.fadeOut ?? EDIT_FADE_FRAMES];
    lines.push(`edit=${[e.vertex, e.frame, ...e.target, ...fade, e.weight ?? 0].join(',')}`);
  }
  for (const p of s.pins ?? []) {
    const fade = [p.fadeIn ?? EDIT_FADE_FRAMES, p.fadeOut ?? EDIT_FADE_FRAMES];
    lines.push(`pin=${[p.a, p.b, p.from, p.to, ...fade, p.weight ?? 0, p.distance ?? 0].join(',')}`);
  }
  return lines.join('\n') + '\n';
}

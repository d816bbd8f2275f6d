// The measures of a retarget onto users' rigs, in JavaScript on the solver's vertices (the
// solver's own report measures against its own targets; these take the rigs' lengths): contact
// error against the reference, bone error against the lengthScale targets, foot slide over the
// solver's plant phases, deepest capsule overlap between characters. Definitions follow
// wasm/src/solver/metrics.h so the figures compare with the solver's.

import { SEGMENTS } from '../solver/body-model.js';

const CONTACT_THRESHOLD_M = 0.25; // metrics.h: inter-character pairs closer than this in the reference

const at = (P, o) => [P[o], P[o + 1], P[o + 2]];
const dist3 = (P, i, j) => Math.hypot(P[i] - P[j], P[i + 1] - P[j + 1], P[i + 2] - P[j + 2]);

/**
 * rigVertexPositions(input, characters, others, carried) -> Float64Array(F*V*3): per vertex of a
 * retargeted character the rig joint mapped to the vertex's own capture joint (else the
 * shallowest rig joint mapped into it), from that rig's world positions. A vertex with no rig
 * joint (capture fingers on a rig without them) is carried by its nearest ancestor vertex that
 * has one: that joint's rig position plus the vertex's offset from it in `carried` (F*V*3), so
 * a contact made with the fingers is still measured at the rig's hand. Other characters'
 * vertices come from `others` (F*V*3).
 */
export function rigVertexPositions(input, characters, others, carried) {
  const V = input.vertices,
    F = input.frames,
    v = input.vertexInfo;
  const out = Float64Array.from(others);
  characters.forEach((entry, c) => {
    if (!entry) return;
    const { transfer: tr, motion } = entry;
    const J = tr.rig.joints.length,
      joints = tr.character.joints,
      j2v = v.jointToVertex[c];
    const chosen = new Map();
    tr.targetToSource.forEach((s, t) => {
      if (s < 0) return;
      const vert = j2v[s];
      const own = v.vertexJoint[vert] === s;
      const prev = chosen.get(vert);
      if (prev === undefined || (own && !prev.own)) chosen.set(vert, { t, own });
    });
    for (let k = v.firstVertex[c]; k < v.firstVertex[c + 1]; k++) {
      let a = v.vertexJoint[k];
      while (a >= 0 && !chosen.has(j2v[a])) a = joints[a].parent;
      if (a < 0) {
        for (let f = 0; f < F; f++) out.fill(NaN, (f * V + k) * 3, (f * V + k) * 3 + 3);
        continue;
      }
      const anchor = j2v[a],
        t = chosen.get(anchor).t;
      for (let f = 0; f < F; f++) {
        for (let d = 0; d < 3; d++) {
          const offset = anchor === k ? 0 : carried[(f * V + k) * 3 + d] - carried[(f * V + anchor) * 3 + d];
          out[(f * V + k) * 3 + d] = motion.world[(f * J + t) * 3 + d] + offset;
        }
      }
    }
  });
  return out;
}

/**
 * Per frame, the sum and count of |d - r| over inter-character vertex pairs within 0.25 m in
 * the reference (metres; NaN positions skipped): contactErrorMm and its per-frame series.
 */
function contactDrift(input, positions) {
  const V = input.vertices,
    ch = input.vertexCharacter,
    ref = input.positions;
  const sum = new Float64Array(input.frames),
    count = new Uint32Array(input.frames);
  for (let f = 0; f < input.frames; f++) {
    const o = f * V * 3;
    for (let a = 0; a < V; a++) {
      for (let b = a + 1; b < V; b++) {
        if (ch[a] === ch[b]) continue;
        const r = dist3(ref, o + 3 * a, o + 3 * b);
        if (r >= CONTACT_THRESHOLD_M) continue;
        const d = dist3(positions, o + 3 * a, o + 3 * b);
        if (!Number.isFinite(d)) continue;
        sum[f] += Math.abs(d - r);
        count[f]++;
      }
    }
  }
  return { sum, count };
}

/** Mean change of inter-character distances of pairs within 0.25 m in the reference (mm); NaN vertices skipped. */
export function contactErrorMm(input, positions) {
  const { sum, count } = contactDrift(input, positions);
  const total = sum.reduce((x, y) => x + y, 0),
    n = count.reduce((x, y) => x + y, 0);
  return { contactErrorMm: n ? (total / n) * 1000 : null, contactPairFrames: n };
}

/** contactErrorMm of each frame alone (mm; 0 where the frame has no close pair). */
export function contactErrorPerFrameMm(input, positions) {
  const { sum, count } = contactDrift(input, positions);
  return Float64Array.from(sum, (x, f) => (count[f] ? (x / count[f]) * 1000 : 0));
}

/**
 * Bone error against the targets: per bone |l - l_target| / l_target with l_target =
 * lengthScale x reference length x the settings' scale x segmentScale (as the solver's targets);
 * mean (eq. 5) and worst, in %, per character.
 */
export function boneErrorPct(input, positions, { scale = [], segmentScale = [] } = {}, only = () => true) {
  const V = input.vertices,
    ref = input.positions;
  const per = new Map();
  for (const b of input.bones) {
    if (!only(b)) continue;
    const r = Math.hypot(...[0, 1, 2].map((k) => ref[3 * b.a + k] - ref[3 * b.b + k]));
    const seg = segmentScale[b.character]?.[SEGMENTS[b.segment]] ?? 1;
    const target = r * (b.lengthScale ?? 1) * (scale[b.character] ?? 1) * seg;
    if (target < 1e-6) continue;
    const e = per.get(b.character) ?? { sum: 0, n: 0, max: 0 };
    for (let f = 0; f < input.frames; f++) {
      const o = f * V * 3;
      const l = Math.hypot(...[0, 1, 2].map((k) => positions[o + 3 * b.a + k] - positions[o + 3 * b.b + k]));
      if (!Number.isFinite(l)) continue;
      const err = Math.abs(l - target) / target;
      e.sum += err;
      e.n++;
      e.max = Math.max(e.max, err);
    }
    per.set(b.character, e);
  }
  return [...per.entries()].map(([character, e]) => ({
    character,
    meanPct: (e.sum / Math.max(1, e.n)) * 100,
    maxPct: e.max * 100,
  }));
}

/** Each plant phase's horizontal drift from its start, frame by frame: onFrame(frame, metres); returns the worst. */
function plantDrift(positions, V, [vert, first, last], onFrame = null) {
  const p0 = at(positions, (first * V + vert) * 3);
  if (!Number.isFinite(p0[0])) return NaN;
  let worst = 0;
  for (let f = first; f <= last; f++) {
    const p = at(positions, (f * V + vert) * 3);
    const d = Math.hypot(p[0] - p0[0], p[2] - p0[2]);
    if (onFrame) onFrame(f, d);
    worst = Math.max(worst, d);
  }
  return worst;
}

/** Planted vertices' horizontal drift from the phase start (mm): mean and max over phases. */
export function footSlideMm(input, positions, plants) {
  let sum = 0,
    max = 0,
    n = 0;
  for (const plant of plants) {
    const worst = plantDrift(positions, input.vertices, plant);
    if (!Number.isFinite(worst)) continue;
    sum += worst;
    max = Math.max(max, worst);
    n++;
  }
  return { footSlideMm: n ? (sum / n) * 1000 : 0, footSlideMaxMm: max * 1000 };
}

/** Per frame, the furthest any planted vertex has slid from where its phase started (mm). */
export function footSlidePerFrameMm(input, positions, plants) {
  const out = new Float64Array(input.frames);
  for (const plant of plants) {
    plantDrift(positions, input.vertices, plant, (f, d) => {
      out[f] = Math.max(out[f], d * 1000);
    });
  }
  return out;
}

/** Closest distance between segments p1-q1 and p2-q2 (Ericson, Real-Time Collision Detection 5.1.9). */
function segmentDistance(p1, q1, p2, q2) {
  const d1 = q1.map((x, k) => x - p1[k]),
    d2 = q2.map((x, k) => x - p2[k]),
    r = p1.map((x, k) => x - p2[k]);
  const dot = (u, w) => u[0] * w[0] + u[1] * w[1] + u[2] * w[2];
  const a = dot(d1, d1),
    e = dot(d2, d2),
    f = dot(d2, r);
  let s, t;
  if (a < 1e-12 && e < 1e-12) return Math.sqrt(dot(r, r));
  if (a < 1e-12) {
    s = 0;
    t = Math.min(1, Math.max(0, f / e));
  } else {
    const c = dot(d1, r);
    if (e < 1e-12) {
      t = 0;
      s = Math.min(1, Math.max(0, -c / a));
    } else {
      const b = dot(d1, d2),
        den = a * e - b * b;
      s = den > 1e-12 ? Math.min(1, Math.max(0, (b * f - c * e) / den)) : 0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = Math.min(1, Math.max(0, -c / a));
      } else if (t > 1) {
        t = 1;
        s = Math.min(1, Math.max(0, (b - c) / a));
      }
    }
  }
  const c1 = p1.map((x, k) => x + d1[k] * s),
    c2 = p2.map((x, k) => x + d2[k] * t);
  return Math.hypot(c1[0] - c2[0], c1[1] - c2[1], c1[2] - c2[2]);
}

/**
 * Per frame, the deepest overlap r1 + r2 - d of capsules of different characters (mm; 0: none),
 * with the solver's bones and `radii` (per bone, metres; default the input's own radii).
 */
export function penetrationPerFrameMm(input, positions, radii = null) {
  const V = input.vertices,
    bones = input.bones,
    B = bones.length;
  const radius = radii ?? bones.map((b) => b.radius);
  const out = new Float64Array(input.frames);
  // per bone its midpoint and half length: pairs whose bounding spheres are apart are skipped
  const mid = new Float64Array(3 * B),
    half = new Float64Array(B);
  for (let f = 0; f < input.frames; f++) {
    const o = f * V * 3;
    for (let i = 0; i < B; i++) {
      const a = o + 3 * bones[i].a,
        b = o + 3 * bones[i].b;
      for (let d = 0; d < 3; d++) mid[3 * i + d] = (positions[a + d] + positions[b + d]) / 2;
      half[i] = dist3(positions, a, b) / 2;
    }
    let worst = 0;
    for (let i = 0; i < B; i++) {
      const A = bones[i];
      if (!Number.isFinite(mid[3 * i] + half[i])) continue;
      for (let j = i + 1; j < B; j++) {
        const Q = bones[j];
        if (Q.character === A.character || !Number.isFinite(mid[3 * j] + half[j])) continue;
        const reach = half[i] + half[j] + radius[i] + radius[j] - worst;
        if (dist3(mid, 3 * i, 3 * j) >= reach) continue; // cannot overlap deeper than the worst so far
        const depth =
          radius[i] +
          radius[j] -
          segmentDistance(
            at(positions, o + 3 * A.a),
            at(positions, o + 3 * A.b),
            at(positions, o + 3 * Q.a),
            at(positions, o + 3 * Q.b),
          );
        worst = Math.max(worst, depth);
      }
    }
    out[f] = worst * 1000;
  }
  return out;
}

/** Frames whose overlap passes this count as penetrating (metrics.h: over 1 mm). */
export const PENETRATION_FRAME_MM = 1;

/** Deepest overlap of capsules of different characters over the clip (mm), and the frames over 1 mm. */
export function penetrationMaxMm(input, positions, radii = null) {
  const per = penetrationPerFrameMm(input, positions, radii);
  return {
    penetrationMaxMm: per.reduce((x, y) => Math.max(x, y), 0),
    penetrationFrames: per.reduce((n, x) => n + (x > PENETRATION_FRAME_MM ? 1 : 0), 0),
  };
}

/**
 * Whether a solver bone is a mapped one: its length target is the rest distance of two rig
 * joints (lengths.js), not inherited (capture fingers and head ends on rigs without them).
 */
export function isMappedBone(input, b) {
  const lt = input.lengthTargets?.[b.character];
  if (!lt) return true;
  const sg = lt.segments[lt.segmentOfJoint.get(b.joint)];
  return Boolean(sg?.pair);
}

/**
 * Bone error of a rig's own motion (what the user gets: the rig's joints by forward kinematics,
 * core/rig/pose.js): per mapped segment of the rig (lengths.js: the two rig joints a capture
 * bone's length target spans) |l - l_rest| / l_rest, l the distance of the two joints in the
 * motion (world, F*J*3), l_rest in the rig's rest pose (restPositions, J*3, the user's scale on
 * it); mean and worst in %.
 */
export function rigBoneErrorPct(world, frames, restPositions, pairs) {
  const J = restPositions.length / 3;
  let sum = 0,
    n = 0,
    max = 0;
  for (const [a, b] of pairs) {
    const rest = Math.hypot(...[0, 1, 2].map((k) => restPositions[3 * a + k] - restPositions[3 * b + k]));
    if (rest < 1e-6) continue;
    for (let f = 0; f < frames; f++) {
      const o = f * J * 3;
      const l = Math.hypot(...[0, 1, 2].map((k) => world[o + 3 * a + k] - world[o + 3 * b + k]));
      const err = Math.abs(l - rest) / rest;
      sum += err;
      n++;
      max = Math.max(max, err);
    }
  }
  return { meanPct: (sum / Math.max(1, n)) * 100, maxPct: max * 100, bones: pairs.length };
}

/** Every measure above for one set of positions (bone errors only where the bones are the solver's). */
export function rigMeasures(input, positions, plants, scales, { bones = true } = {}) {
  return {
    ...contactErrorMm(input, positions),
    ...(bones
      ? {
          boneError: boneErrorPct(input, positions, scales),
          mappedBoneError: boneErrorPct(input, positions, scales, (b) => isMappedBone(input, b)),
        }
      : {}),
    ...footSlideMm(input, positions, plants),
    ...penetrationMaxMm(input, positions),
  };
}

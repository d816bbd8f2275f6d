// The rig's rigid shapes, as the solver and the rig fit both see them. A mapped rig joint t
// carries, at fixed offsets in its own frame, every mapped joint it reaches through joints that
// do not turn on their own: unmapped joints (they keep their rest local transform, pose.js) and
// mapped joints that share t's solver vertex without being at t's place (a clavicle mapped into
// CMU's Spine1 vertex: the vertex cannot turn it, so it is held at its rest). Those reached in
// other vertices are t's rigid points; a mapped joint at t's very place (CMU's LHipJoint in the
// Hips vertex, a joint of the capture's own BVH) turns on its own and starts its own shape.
//
// rigShapeClusters turns them into the solver's clusters (wasm/src/solver/terms/rig_shape_term.h):
// per mapped joint with points, the root vertex and per point its vertex and its rest offset
// from the root (metres, the rig's rest pose), with the user's scale segment of the point.

import { SEGMENTS, boneKind } from '../solver/body-model.js';
import { rigFromCharacter, rigRestPose } from './rig.js';
import { chainLength, heightOf } from './lengths.js';

// A joint of the same vertex closer than this share of the rig's height is at its parent's place
const AT_PLACE = 1e-3;

const distance = (P, a, b) => Math.hypot(P[3 * a] - P[3 * b], P[3 * a + 1] - P[3 * b + 1], P[3 * a + 2] - P[3 * b + 2]);

/**
 * rigidPoints(rig, targetToSource, vertexOf, rest?, { offPlace }) -> per rig joint the rig joints
 * held at fixed offsets in its frame and mapped into other vertices (empty for unmapped joints).
 * vertexOf(t): the solver vertex of rig joint t (-1 unmapped). rest: rigRestPose(rig), when the
 * caller has it. offPlace false: not through joints off their vertex's place (the bones the naive
 * copy's rest alignment has always used: a chest's neck, not its shoulders).
 */
export function rigidPoints(rig, targetToSource, vertexOf, rest = rigRestPose(rig), { offPlace = true } = {}) {
  const P = rest.positions,
    tol = AT_PLACE * heightOf(P);
  const kids = rig.joints.map(() => []);
  rig.joints.forEach((j, t) => {
    if (j.parent >= 0) kids[j.parent].push(t);
  });
  const away = (a, b) => distance(P, a, b) >= tol;
  return rig.joints.map((_, t) => {
    if (targetToSource[t] < 0) return [];
    const out = [];
    const walk = (x) => {
      for (const c of kids[x]) {
        if (targetToSource[c] < 0) walk(c);
        else if (vertexOf(c) !== vertexOf(t)) out.push(c);
        else if (offPlace && away(c, t)) walk(c);
      }
    };
    walk(t);
    return out;
  });
}

/**
 * offPlaceAnchors(rig, targetToSource, vertexOf, rest?) -> per rig joint the mapped joint at its
 * vertex's place that it shares the vertex with while away from it (a clavicle in the chest's
 * vertex: the chest), else -1.
 */
export function offPlaceAnchors(rig, targetToSource, vertexOf, rest = rigRestPose(rig)) {
  const P = rest.positions,
    tol = AT_PLACE * heightOf(P);
  const away = (a, b) => distance(P, a, b) >= tol;
  const anchor = new Array(rig.joints.length).fill(-1);
  rig.joints.forEach((j, t) => {
    if (targetToSource[t] < 0) return;
    let p = j.parent;
    while (p >= 0 && targetToSource[p] < 0) p = rig.joints[p].parent;
    if (p < 0 || vertexOf(p) !== vertexOf(t)) return;
    const a = anchor[p] >= 0 ? anchor[p] : p;
    if (away(a, t)) anchor[t] = a;
  });
  return anchor;
}

/**
 * rigShapeClusters(character, jointToVertex, rig, targetToSource, bones) -> [{ root, points:
 * [{ vertex, offset: [x, y, z], segment }] }]: the clusters of the rig shape term. bones: the
 * solver's bones ({ a, b, lengthScale }). A two-point cluster is a length: kept where the rig
 * asks for another length than the capture's (lengthScale not 1: the Laplacian, made from the
 * capture's proportions, pulls against it, and the bone term alone leaves 1-3 % there) and where
 * it spans several capture bones (a rig spine of fewer joints than the capture's holds its ends
 * at a fixed distance); a bone of the capture's own length is the bone term's, as in a scaled copy.
 */
export function rigShapeClusters(character, jointToVertex, rig, targetToSource, bones = []) {
  const rest = rigRestPose(rig),
    P = rest.positions,
    src = character.joints;
  const Ps = rigRestPose(rigFromCharacter(character)).positions;
  const vOf = (t) => (targetToSource[t] >= 0 ? jointToVertex[targetToSource[t]] : -1);
  const key = (a, b) => `${Math.min(a, b)},${Math.max(a, b)}`;
  const ownLength = new Set(bones.filter((b) => Math.abs((b.lengthScale ?? 1) - 1) < 1e-6).map((b) => key(b.a, b.b)));
  const clusters = [];
  // a joint off its vertex's place is no root: its points are held by the joint at the place
  const anchors = offPlaceAnchors(rig, targetToSource, vOf, rest);
  rigidPoints(rig, targetToSource, vOf, rest).forEach((pts, t) => {
    if (anchors[t] >= 0) return;
    const root = vOf(t),
      seen = new Set([root]),
      points = [];
    for (const c of pts) {
      const vertex = vOf(c);
      if (seen.has(vertex)) continue; // two rig joints in one vertex: the first (shallowest) holds it
      seen.add(vertex);
      const offset = [0, 1, 2].map((k) => P[3 * c + k] - P[3 * t + k]);
      const segment = SEGMENTS.indexOf(boneKind(character.joints, targetToSource[c]).segment);
      points.push({ vertex, offset, segment });
      // capture joints between (a capture spine onto a rig spine of fewer joints): on the rig's
      // straight segment at their share of the capture's length along the bones (lengths.js)
      const total = chainLength(src, jointToVertex, Ps, targetToSource[c], root);
      for (let x = src[targetToSource[c]].parent; x >= 0 && jointToVertex[x] !== root; x = src[x].parent) {
        const u = jointToVertex[x];
        if (seen.has(u) || total < 1e-9) continue;
        seen.add(u);
        const share = chainLength(src, jointToVertex, Ps, x, root) / total;
        const seg = SEGMENTS.indexOf(boneKind(src, x).segment);
        points.push({ vertex: u, offset: offset.map((o) => o * share), segment: seg });
      }
    }
    if (!points.length) return;
    if (points.length === 1 && ownLength.has(key(root, points[0].vertex))) return;
    clusters.push({ root, points });
  });
  return clusters;
}

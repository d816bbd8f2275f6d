// Per-bone length targets of the solver's bones for a character retargeted onto a user's rig.
// The solver's bones join merged capture joints (scene/vertices.js). The capture joints that a
// target joint maps to are anchors; the bones between two anchors form a segment whose target
// length is the rig's rest distance between the two mapped target joints (twist bones lie on
// the bone, so that is the chain length through them) and every bone of the segment takes the
// segment's ratio (a capture chain of other joint count keeps its shape). Bones below the last
// anchor (capture fingers when the rig has none) take the ratio of the bone above them. A
// segment's capture length is its length along the bones (chainLength).

import { rigFromCharacter, rigRestPose } from './rig.js';

const dist = (P, i, Q, j) => Math.hypot(P[3 * i] - Q[3 * j], P[3 * i + 1] - Q[3 * j + 1], P[3 * i + 2] - Q[3 * j + 2]);

/** The vertical extent of the positions P (x y z per point; metres), at least 1 um. */
export function heightOf(P) {
  let lo = Infinity,
    hi = -Infinity;
  for (let i = 1; i < P.length; i += 3) {
    lo = Math.min(lo, P[i]);
    hi = Math.max(hi, P[i]);
  }
  return Math.max(hi - lo, 1e-6);
}

/**
 * rigLengthTargets(character, jointToVertex, rig, targetToSource) -> { scaleOfJoint: Float64Array
 * (per source joint: lengthScale of the bone ending there, 1 where no bone ends), segments: [{
 * joint, from, to, targetM, sourceM, ratio, pair: [rig joint, rig joint] | undefined }] (for the
 * report and the radii), segmentOfJoint (source joint -> its segment), heightRatio }.
 * jointToVertex: the character's joint -> vertex map (any numbering); targetToSource from
 * validateMapping.
 */
export function rigLengthTargets(character, jointToVertex, rig, targetToSource) {
  const src = character.joints;
  const Ps = rigRestPose(rigFromCharacter(character)).positions;
  const Pt = rigRestPose(rig).positions;
  const tj = rig.joints;
  const atVertex = new Map(); // vertex -> target joints mapped into it
  targetToSource.forEach((s, t) => {
    if (s < 0) return;
    const v = jointToVertex[s];
    if (!atVertex.has(v)) atVertex.set(v, []);
    atVertex.get(v).push(t);
  });
  const tDepth = [];
  tj.forEach((j, t) => {
    tDepth[t] = j.parent < 0 ? 0 : tDepth[j.parent] + 1;
  });
  const kids = src.map(() => []);
  src.forEach((j, i) => {
    if (j.parent >= 0) kids[j.parent].push(i);
  });
  const vertexJoint = new Map(); // vertex -> its first (representative) source joint
  src.forEach((_, i) => {
    if (!vertexJoint.has(jointToVertex[i])) vertexJoint.set(jointToVertex[i], i);
  });
  const heightRatio = heightOf(Pt) / heightOf(Ps);

  const scaleOfJoint = new Float64Array(src.length).fill(1);
  const segments = [],
    segmentOfJoint = new Map();
  src.forEach((j, i) => {
    if (j.parent < 0 || jointToVertex[i] === jointToVertex[j.parent]) return;
    // the anchor above: the first ancestor whose vertex has a target joint
    let up = j.parent;
    while (up >= 0 && !atVertex.has(jointToVertex[up])) up = src[up].parent;
    // the anchor at or below: breadth first through the subtree
    let down = -1;
    for (const queue = [i]; queue.length && down < 0;) {
      const x = queue.shift();
      if (atVertex.has(jointToVertex[x])) down = x;
      else queue.push(...kids[x]);
    }
    if (up < 0 || down < 0) {
      // nothing of the rig below (or above): the ratio of the bone above this one
      const above = up >= 0 && src[up].parent >= 0 ? nearestBoneEnd(src, jointToVertex, up) : -1;
      scaleOfJoint[i] = above >= 0 ? scaleOfJoint[above] : heightRatio;
      segmentOfJoint.set(i, segments.length);
      const from = up >= 0 ? src[up].name : null;
      segments.push({ joint: j.name, from, to: null, ratio: scaleOfJoint[i], inherited: true });
      return;
    }
    const U = jointToVertex[up],
      D = jointToVertex[down];
    const pair = targetPair(tj, tDepth, targetToSource, jointToVertex, atVertex.get(D), U);
    const sourceM = chainLength(src, jointToVertex, Ps, down, U);
    const targetM = pair ? dist(Pt, pair[1], Pt, pair[0]) : sourceM * heightRatio;
    const ratio = sourceM > 1e-9 ? targetM / sourceM : heightRatio;
    scaleOfJoint[i] = ratio;
    segmentOfJoint.set(i, segments.length);
    const [from, to] = pair ? [tj[pair[0]].name, tj[pair[1]].name] : [null, null];
    segments.push({ joint: j.name, from, to, targetM, sourceM, ratio, pair });
  });
  return { scaleOfJoint, segments, segmentOfJoint, heightRatio };
}

/**
 * The capture's rest length along its bones from joint `from` up to the vertex U: the straight
 * distance for one bone; for a chain of several (a capture spine onto a rig spine of fewer
 * joints) the sum, so the rig's straight segment takes the chain stretched straight and the
 * joints between sit on it at their share of the length (shape.js holds them there).
 */
export function chainLength(src, jointToVertex, Ps, from, U) {
  let sum = 0;
  for (let x = from; x >= 0 && jointToVertex[x] !== U;) {
    let p = src[x].parent;
    while (p >= 0 && jointToVertex[p] === jointToVertex[x]) p = src[p].parent;
    if (p < 0) break;
    sum += dist(Ps, x, Ps, p);
    x = p;
  }
  return sum;
}

/** The joint whose bone ends at joint j's vertex (j itself, or the merged joint that has the bone). */
function nearestBoneEnd(src, jointToVertex, j) {
  let x = j;
  while (src[x].parent >= 0 && jointToVertex[src[x].parent] === jointToVertex[x]) x = src[x].parent;
  return x;
}

/**
 * [tU, tD]: of the target joints mapped into the lower anchor's vertex, the shallowest that has
 * a mapped target ancestor in the upper anchor's vertex; tU the topmost such ancestor (a chest
 * and a clavicle that both map into CMU's Spine1 vertex: the arm's segment starts at the chest).
 */
function targetPair(tj, tDepth, targetToSource, jointToVertex, lowers, U) {
  const vOf = (t) => (targetToSource[t] >= 0 ? jointToVertex[targetToSource[t]] : -1);
  for (const tD of [...lowers].sort((a, b) => tDepth[a] - tDepth[b])) {
    let tU = -1;
    for (let p = tj[tD].parent; p >= 0; p = tj[p].parent) {
      const v = vOf(p);
      if (v === U) tU = p;
      else if (v >= 0) break;
    }
    if (tU >= 0) return [tU, tD];
  }
  return null;
}

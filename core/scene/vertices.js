// Interaction-mesh vertices of a scene: every joint of every character, with joints that
// coincide in every frame merged into one vertex (a zero offset and no position channels:
// CMU's LHipJoint, LowerBack, Neck, LeftShoulder, finger bases), End Sites included.

import { forwardKinematics } from './fk.js';
import { restPoseExtent } from './units.js';

// Offsets shorter than this share of the skeleton's size are the same point: exporters write
// 1e-6 cm where a BVH has 0 (about 0.2 mm on a human).
const COINCIDENT = 1e-4;

/** A test for offsets that are the same point as their parent, for this character's size. */
export function coincidentOffsetTest(character) {
  const tiny = COINCIDENT * Math.max(restPoseExtent(character), 1e-12);
  return (offset) => Math.hypot(...offset) < tiny;
}

/** jointToVertex for one character (local vertex indices) and the representative joint of each. */
export function mergeCoincidentJoints(character) {
  const { joints } = character;
  const jointToVertex = new Int32Array(joints.length);
  const vertexJoint = [];
  const coincident = coincidentOffsetTest(character);
  joints.forEach((j, i) => {
    const zero = coincident(j.offset);
    const moves = j.channels.some((c) => c.endsWith('position'));
    if (j.parent >= 0 && zero && !moves) {
      jointToVertex[i] = jointToVertex[j.parent];
    } else {
      jointToVertex[i] = vertexJoint.length;
      vertexJoint.push(i);
    }
  });
  return { jointToVertex, vertexJoint };
}

/**
 * sceneVertices(scene) -> { count, characterOf, vertexJoint, jointToVertex, firstVertex,
 *   bones, positionsAt(frame, out?) }.
 * Vertices of character c occupy [firstVertex[c], firstVertex[c+1]). bones are
 * { a, b, character, joint } vertex pairs (parent vertex a, child vertex b) for every joint
 * whose vertex differs from its parent's. Positions are in metres.
 */
export function sceneVertices(scene) {
  const characterOf = [];
  const vertexJoint = [];
  const jointToVertex = [];
  const firstVertex = [];
  const bones = [];
  const positions = [];
  scene.characters.forEach((ch, c) => {
    const base = characterOf.length;
    firstVertex.push(base);
    const m = mergeCoincidentJoints(ch);
    const global = Int32Array.from(m.jointToVertex, (v) => v + base);
    jointToVertex.push(global);
    m.vertexJoint.forEach((j) => {
      characterOf.push(c);
      vertexJoint.push(j);
    });
    ch.joints.forEach((j, i) => {
      if (j.parent >= 0 && global[i] !== global[j.parent])
        bones.push({ a: global[j.parent], b: global[i], character: c, joint: i });
    });
    // forward kinematics per frame asked for, not of every frame up front: the solver input
    // samples a 120 fps take at 30 fps, and a long take's joints would be 50 MB per character
    const J = ch.joints.length;
    positions.push({
      ch,
      frame: new Float64Array(3 * J),
      worldR: new Float64Array(9 * J),
      vertexJoint: m.vertexJoint,
      base,
    });
  });
  firstVertex.push(characterOf.length);
  const count = characterOf.length;
  const positionsAt = (frame, out = new Float64Array(3 * count)) => {
    for (const p of positions) {
      const s = p.ch.unitMeters;
      forwardKinematics(p.ch, frame, p.frame, p.worldR);
      p.vertexJoint.forEach((j, v) => {
        const o = 3 * (p.base + v);
        out[o] = p.frame[3 * j] * s;
        out[o + 1] = p.frame[3 * j + 1] * s;
        out[o + 2] = p.frame[3 * j + 2] * s;
      });
    }
    return out;
  };
  return {
    count,
    characterOf: Int32Array.from(characterOf),
    vertexJoint,
    jointToVertex,
    firstVertex,
    bones,
    positionsAt,
  };
}

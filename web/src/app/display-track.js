// Vertex tracks (solver frames x vertices x 3, metres) -> what the viewer draws: per character
// its skeleton read through the joint -> vertex map, the vertex track for overlays.
// No React here.
import { characterColor } from './colors.js';

/**
 * Scene + solver input -> the viewer's skeleton descriptions, drawn from the vertex track
 * `positions` as it is (frames, vertexOf: the joints' vertices, stride: the vertex count; no copy
 * of a long take's every frame) with firstFrame, the joints of frame 0 (J * 3), for what reads one pose.
 */
export function viewerFigures(scene, input, positions, names, { color } = {}) {
  return scene.characters.map((ch, c) => {
    const vertexOf = input.vertexInfo.jointToVertex[c];
    const firstFrame = new Float32Array(3 * vertexOf.length);
    vertexOf.forEach((v, j) => firstFrame.set(positions.subarray(3 * v, 3 * v + 3), 3 * j));
    return {
      name: names?.[c] ?? ch.name,
      color: color ?? characterColor(c),
      jointNames: ch.joints.map((j) => j.name),
      parents: Int32Array.from(ch.joints, (j) => j.parent),
      frames: positions,
      vertexOf,
      stride: input.vertices,
      firstFrame,
      frameCount: input.frames,
    };
  });
}

/** A vertex track the overlays read: { count, characterOf, positionsAt(frame, out) }. */
export function vertexTrack(input, positions) {
  const V = input.vertices;
  return {
    count: V,
    characterOf: input.vertexCharacter,
    frames: input.frames,
    positions,
    positionsAt(frame, out = new Float64Array(3 * V)) {
      const f = Math.max(0, Math.min(input.frames - 1, frame | 0));
      for (let k = 0; k < 3 * V; k++) out[k] = positions[f * V * 3 + k];
      return out;
    },
  };
}

// Vertex tracks (solver frames x vertices x 3, metres) -> what the viewer draws: per character
// joint positions per frame, the vertex track for overlays, bones for collision capsules.
// No React here.
import { characterColor } from './colors.js';

/** Joint frames of character c from a vertex track: Float32Array(frames * J * 3). */
export function jointFrames(input, c, positions, out = null) {
  const map = input.vertexInfo.jointToVertex[c];
  const J = map.length,
    V = input.vertices,
    F = input.frames;
  const frames = out && out.length === F * J * 3 ? out : new Float32Array(F * J * 3);
  for (let f = 0; f < F; f++) {
    const vb = f * V * 3,
      jb = f * J * 3;
    for (let j = 0; j < J; j++) {
      const o = vb + 3 * map[j],
        d = jb + 3 * j;
      frames[d] = positions[o];
      frames[d + 1] = positions[o + 1];
      frames[d + 2] = positions[o + 2];
    }
  }
  return frames;
}

/** Scene + solver input -> the viewer's skeleton descriptions (frames from `positions`). */
export function viewerFigures(scene, input, positions, names, { color } = {}) {
  return scene.characters.map((ch, c) => ({
    name: names?.[c] ?? ch.name,
    color: color ?? characterColor(c),
    jointNames: ch.joints.map((j) => j.name),
    parents: Int32Array.from(ch.joints, (j) => j.parent),
    frames: jointFrames(input, c, positions),
    frameCount: input.frames,
  }));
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

// An independent reader for checking exported BVH files: three.js's BVHLoader (not the
// project's parser and forward kinematics). World positions of every bone, End Sites included,
// in file units, for every motion line of the file (the T-pose line too).
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';

/** threeBvhPositions(text) -> { frames, bones, names, frameTime, positions: Float64Array(frames*bones*3) } */
export function threeBvhPositions(text) {
  const { skeleton, clip } = new BVHLoader().parse(text);
  const bones = skeleton.bones;
  const tracks = clip.tracks.map((t) => {
    const [name, property] = t.name.split('.');
    return { bone: skeleton.getBoneByName(name), property, values: t.values, times: t.times };
  });
  const frames = tracks[0].times.length;
  const frameTime = frames > 1 ? tracks[0].times[1] - tracks[0].times[0] : 0;
  const positions = new Float64Array(frames * bones.length * 3);
  const roots = bones.filter((b) => !b.parent || !bones.includes(b.parent));
  for (let f = 0; f < frames; f++) {
    for (const t of tracks) {
      if (t.property === 'position') t.bone.position.fromArray(t.values, 3 * f);
      else t.bone.quaternion.fromArray(t.values, 4 * f);
    }
    for (const r of roots) r.updateMatrixWorld(true);
    bones.forEach((b, i) => {
      const e = b.matrixWorld.elements;
      positions.set([e[12], e[13], e[14]], (f * bones.length + i) * 3);
    });
  }
  return { frames, bones: bones.length, names: bones.map((b) => b.name), frameTime, positions };
}

/**
 * Largest and mean distance (metres) between the joints of two BVH files with the same
 * hierarchy: every line f of B against line frameOf(f) of A (default: the same line, and
 * then the frame counts must agree). -> { maxM, meanM, worst: { frame, bone } }.
 */
export function bvhDeviation(textA, textB, unitMeters, frameOf = null) {
  const a = threeBvhPositions(textA),
    b = threeBvhPositions(textB);
  if ((!frameOf && a.frames !== b.frames) || a.bones !== b.bones) {
    throw new Error(`shapes differ: ${a.frames}x${a.bones} vs ${b.frames}x${b.bones}`);
  }
  const J = a.bones;
  let maxM = 0,
    sum = 0,
    worst = null;
  for (let f = 0; f < b.frames; f++) {
    const g = frameOf ? frameOf(f) : f;
    for (let j = 0; j < J; j++) {
      const p = (g * J + j) * 3,
        q = (f * J + j) * 3;
      const d =
        unitMeters *
        Math.hypot(
          a.positions[p] - b.positions[q],
          a.positions[p + 1] - b.positions[q + 1],
          a.positions[p + 2] - b.positions[q + 2],
        );
      sum += d;
      if (d > maxM) {
        maxM = d;
        worst = { frame: f, bone: j };
      }
    }
  }
  return { maxM, meanM: sum / (b.frames * J), worst };
}

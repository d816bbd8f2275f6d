// Solved prop points -> each prop's motion for export: its rigid pose fitted per solver frame
// (core/scene/prop.js fitPropPose), sampled at the export frames, written as a GLB node (all
// props) and as a BVH with one root (moving props). Values flow one way: solve -> pose -> file.
import { fitPropPose, propPoseAt } from '../scene/prop.js';
import { matrixToEuler } from '../scene/rotation.js';
import { writeBVH } from '../formats/bvh.js';
import { writePropGLB } from '../formats/prop-gltf-write.js';

/** solvedPropPoses(input, positions) -> per prop Float64Array(frames * 12), at the solver's frames. */
export function solvedPropPoses(input, positions) {
  const V = input.vertices;
  return (input.props ?? []).map((p) => {
    const poses = new Float64Array(input.frames * 12);
    const n = p.points.length;
    const pts = new Float64Array(n * 3);
    for (let i = 0; i < input.frames; i++) {
      for (let k = 0; k < n; k++) for (let a = 0; a < 3; a++) pts[3 * k + a] = positions[(i * V + p.points[k]) * 3 + a];
      poses.set(fitPropPose(p.prop, pts), i * 12);
    }
    return poses;
  });
}

/**
 * exportedProps(scene, input, positions, { times }) -> [{ prop, poses }]: each prop's solved pose at
 * the export times (scene frames, export-frames.js exportTimes), blended between solver frames.
 */
export function exportedProps(input, positions, times) {
  const solved = solvedPropPoses(input, positions);
  const map = input.frameMap;
  const step = map.length > 1 ? map[1] - map[0] : 1;
  return (input.props ?? []).map((p, k) => {
    const track = { frameCount: input.frames, pose: solved[k] };
    const poses = new Float64Array(times.length * 12);
    times.forEach((t, i) => poses.set(propPoseAt(track, (t - map[0]) / step), i * 12));
    return { prop: p.prop, poses };
  });
}

/** A moving prop's motion as a BVH Character: one root at the box's min corner, an End Site at the max one. */
export function propCharacter(prop, poses, frameTime) {
  const frames = poses.length / 12;
  const size = [0, 1, 2].map((k) => prop.box.max[k] - prop.box.min[k]);
  const motion = new Float64Array(frames * 6);
  let prev = null;
  for (let f = 0; f < frames; f++) {
    const R = poses.subarray(f * 12, f * 12 + 9),
      t = poses.subarray(f * 12 + 9, f * 12 + 12);
    const m = prop.box.min;
    for (let r = 0; r < 3; r++) motion[f * 6 + r] = R[3 * r] * m[0] + R[3 * r + 1] * m[1] + R[3 * r + 2] * m[2] + t[r];
    const e = matrixToEuler(R, 'ZYX');
    if (prev) for (let k = 0; k < 3; k++) e[k] += 360 * Math.round((prev[k] - e[k]) / 360); // continuous angles
    motion.set(e, f * 6 + 3);
    prev = e;
  }
  return {
    name: prop.name,
    source: { file: `${prop.name}.bvh`, format: 'bvh' },
    unitMeters: 1,
    frameTime,
    frameCount: frames,
    channelCount: 6,
    restFrame: null,
    motion,
    joints: [
      {
        name: prop.name,
        parent: -1,
        offset: [0, 0, 0],
        channels: ['Xposition', 'Yposition', 'Zposition', 'Zrotation', 'Yrotation', 'Xrotation'],
        channelOffset: 0,
        isEndSite: false,
      },
      { name: `${prop.name}_End`, parent: 0, offset: size, channels: [], channelOffset: 6, isEndSite: true },
    ],
  };
}

/** The files of the props' export: NAME.glb for every prop, NAME.bvh for a moving one ([name, bytes|text]). */
export function propFiles(exported, frameTime) {
  const files = [];
  for (const { prop, poses } of exported) {
    files.push([`${prop.name}.glb`, writePropGLB(prop, { poses, frameTime })]);
    if (prop.kind === 'moving')
      files.push([`${prop.name}.bvh`, writeBVH(propCharacter(prop, poses, frameTime), { includeRestFrame: false })]);
  }
  return files;
}

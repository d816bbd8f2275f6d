// The joint positions to export, at the export frame rate (by default the capture's): the solved
// displacement is interpolated onto the export frames and added to the reference motion there,
// so the input's detail finer than the solver's frame rate (120 fps mocap, a 30 fps solve)
// survives and a solve that changes nothing returns the input frame for frame.
//   x(t) = ref(t) + D(t),  D(i) = solved(i) - input.positions(i) at solver frame i (scene frame
//   input.frameMap[i]), D linear in t between solver frames and held beyond the first and last;
//   ref(t): the scene's joints (metres), linear between scene frames for fractional t.
import { characterPositionsMeters } from '../scene/fk.js';

/**
 * Scene frames (fractional when resampled) of the export frames over the solved range: from the
 * first solver frame to `end`, the last scene frame the input was built for (default: the last
 * solver frame and the capture frames after it up to the next solver frame, clip end included).
 */
export function exportTimes(scene, input, { exportFps = scene.fps, end } = {}) {
  const map = input.frameMap,
    first = map[0];
  const solverStep = map.length > 1 ? map[1] - map[0] : 1;
  const last = end ?? Math.min(scene.frameCount - 1, Math.floor(map[map.length - 1] + solverStep - 1e-6));
  const step = scene.fps / exportFps;
  const times = [];
  for (let t = first; t <= last + 1e-9; t += step) times.push(t);
  return times;
}

/**
 * exportJointTracks(scene, input, positions, times) -> per character c a function
 * joints(k) -> Float64Array(3 * J_c), the export frame k's joint positions in metres.
 */
export function exportJointTracks(scene, input, positions, times) {
  const V = input.vertices,
    map = input.frameMap;
  // solver frame interval and weight of each export time (times ascend: one pass, not one per time)
  let i = 0;
  const at = times.map((t) => {
    while (i + 1 < map.length && map[i + 1] <= t + 1e-9) i++;
    const j = Math.min(i + 1, map.length - 1);
    const w = j > i ? Math.min(1, Math.max(0, (t - map[i]) / (map[j] - map[i]))) : 0;
    return { i, j, w };
  });
  const D = (i, v, k) => positions[(i * V + v) * 3 + k] - input.positions[(i * V + v) * 3 + k];
  return scene.characters.map((ch, c) => {
    const J = ch.joints.length,
      ref = characterPositionsMeters(ch),
      toVertex = input.vertexInfo.jointToVertex[c];
    return (k) => {
      const t = times[k],
        f0 = Math.floor(t + 1e-9),
        f1 = Math.min(f0 + 1, ch.frameCount - 1),
        u = Math.max(0, t - f0);
      const { i, j, w } = at[k];
      const out = new Float64Array(3 * J);
      for (let q = 0; q < J; q++) {
        const v = toVertex[q];
        for (let a = 0; a < 3; a++) {
          const r = ref[(f0 * J + q) * 3 + a] * (1 - u) + (u > 1e-9 ? u * ref[(f1 * J + q) * 3 + a] : 0);
          out[3 * q + a] = r + (1 - w) * D(i, v, a) + w * D(j, v, a);
        }
      }
      return out;
    };
  });
}

/**
 * exportVertexPositions(input, positions, times) -> Float64Array(times.length * V * 3): the
 * solver's vertices at the export times, x(t) = ref(t) + D(t) as for the joints above (the
 * users' rigs are fitted to these, so they are written at the same frames as plain exports).
 */
export function exportVertexPositions(input, positions, times) {
  const V = input.vertices,
    map = input.frameMap,
    v = input.vertexInfo;
  const out = new Float64Array(times.length * V * 3);
  const a = new Float64Array(3 * V),
    b = new Float64Array(3 * V);
  let i = 0;
  times.forEach((t, k) => {
    while (i + 1 < map.length && map[i + 1] <= t + 1e-9) i++;
    const j = Math.min(i + 1, map.length - 1);
    const w = j > i ? Math.min(1, Math.max(0, (t - map[i]) / (map[j] - map[i]))) : 0;
    const f0 = Math.floor(t + 1e-9),
      u = Math.max(0, t - f0);
    v.positionsAt(f0, a);
    if (u > 1e-9) v.positionsAt(f0 + 1, b);
    for (let q = 0; q < 3 * V; q++) {
      const r = u > 1e-9 ? a[q] * (1 - u) + b[q] * u : a[q];
      const D =
        (1 - w) * (positions[i * V * 3 + q] - input.positions[i * V * 3 + q]) +
        w * (positions[j * V * 3 + q] - input.positions[j * V * 3 + q]);
      out[k * V * 3 + q] = r + D;
    }
  });
  return out;
}

// Solved vertex positions -> one Character per input character with the scaled skeleton and
// fitted rotations, ready for writeBVH (or glTF). Used by the CLI and the editor's export.
import { boneKind } from './body-model.js';
import { exportDeviation, fitCharacterMotion } from './fit-rotations.js';
import { exportJointTracks, exportTimes } from './export-frames.js';

const PROGRESS_FRAMES = 1024; // export frames fitted between two onProgress calls

/**
 * retargetedCharacters(scene, input, positions, { scale, segmentScale, exportFps, end, onProgress }) ->
 *   { characters: Character[], maxDeviationM, jointTracks }
 * input: buildSolverInput's result; positions: frames*vertices*3 (metres, any typed array).
 * The motion is written at exportFps (default: the scene's, the capture's own frames) over the
 * solved range up to scene frame `end` (export-frames.js). jointTracks: per character the solver's
 * joints at those frames (k -> Float64Array(3 J), metres), what the rotations were fitted to.
 * onProgress(fraction) over the characters' frames as they are fitted (a 10-minute take's fit
 * takes minutes).
 */
export function retargetedCharacters(scene, input, positions, options) {
  const { scale, segmentScale = [], exportFps = scene.fps, end, onProgress } = options;
  const times = exportTimes(scene, input, { exportFps, end });
  const tracks = exportJointTracks(scene, input, positions, times);
  let maxDeviationM = 0;
  const characters = scene.characters.map((ch, c) => {
    const seg = segmentScale[c] ?? {};
    const s = scale?.[c] ?? 1;
    const jointScale = ch.joints.map((j, i) => (j.parent < 0 ? 1 : s * (seg[boneKind(ch.joints, i).segment] ?? 1)));
    const joints = tracks[c];
    const n = scene.characters.length * times.length;
    const report = (k) => {
      if (k % PROGRESS_FRAMES === 0) onProgress((c * times.length + k) / n);
      return joints(k);
    };
    const fitted = fitCharacterMotion(ch, jointScale, onProgress ? report : joints, times.length, (k) => times[k]);
    fitted.frameTime = exportFps === scene.fps ? ch.frameTime : 1 / exportFps;
    maxDeviationM = Math.max(maxDeviationM, exportDeviation(fitted, joints));
    return fitted;
  });
  return { characters, maxDeviationM, jointTracks: tracks };
}

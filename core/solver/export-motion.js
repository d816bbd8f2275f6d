// Solved vertex positions -> one Character per input character with the scaled skeleton and
// fitted rotations, ready for writeBVH (or glTF). Used by the CLI and the editor's export.
import { boneKind } from './body-model.js';
import { exportDeviation, fitCharacterMotion } from './fit-rotations.js';

/**
 * retargetedCharacters(scene, input, positions, { scale, segmentScale }) ->
 *   { characters: Character[], maxDeviationM }
 * input: buildSolverInput's result; positions: frames*vertices*3 (metres, any typed array).
 */
export function retargetedCharacters(scene, input, positions, { scale, segmentScale = [] }) {
  const v = input.vertexInfo;
  let maxDeviationM = 0;
  const characters = scene.characters.map((ch, c) => {
    const map = v.jointToVertex[c];
    const seg = segmentScale[c] ?? {};
    const s = scale?.[c] ?? 1;
    const jointScale = ch.joints.map((j, i) => (j.parent < 0 ? 1 : s * (seg[boneKind(ch.joints, i).segment] ?? 1)));
    const joints = (f) => {
      const out = new Float64Array(3 * ch.joints.length);
      for (let j = 0; j < ch.joints.length; j++) for (let k = 0; k < 3; k++) out[3 * j + k] = positions[(f * input.vertices + map[j]) * 3 + k];
      return out;
    };
    const fitted = fitCharacterMotion(ch, jointScale, joints, input.frames, (f) => input.frameMap[f]);
    fitted.frameTime = 1 / input.fps;
    maxDeviationM = Math.max(maxDeviationM, exportDeviation(fitted, joints));
    return fitted;
  });
  return { characters, maxDeviationM };
}

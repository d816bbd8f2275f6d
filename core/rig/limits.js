// What readRig accepts, in one place, and the error it throws for everything else. The limits
// keep a browser tab (and the server's upload check) from parsing, skinning and drawing a mesh
// the solver and the viewer have no use for: a film-quality body is decimated before retargeting.

import { FormatError } from '../formats/errors.js';

export const RIG_LIMITS = Object.freeze({
  maxVertices: 200_000, // skinned vertices over all meshes (a game character has 5k-60k)
  maxJoints: 1_024, // more than any humanoid rig with face and finger bones
  minTreeJoints: 3, // a glTF node tree without a skin counts as a skeleton from this size
  bindTolerance: { metres: 1e-3, degrees: 1 }, // bind pose vs rest pose, for the warning
});

/**
 * A FormatError (so the server answers 400 with it, as for clips) with a machine-readable code:
 * 'no-skeleton' | 'too-many-vertices' | 'too-many-joints' | 'damaged' | 'unsupported'.
 * reason is a predicate of the file: "<file> has no skeleton ...".
 */
export function rigError(code, reason, file) {
  const err = new FormatError(reason, { file });
  err.message = `${file || 'the file'} ${reason}`;
  err.code = code;
  return err;
}

export const NO_SKELETON = 'has no skeleton (no bones or joints): load a rigged character';

export function tooManyVertices(file, count, max) {
  return rigError(
    'too-many-vertices',
    `has ${count} vertices; the limit is ${max}: ` + 'decimate the mesh (a retarget target needs a few thousand)',
    file,
  );
}

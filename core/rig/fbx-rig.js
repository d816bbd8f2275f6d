// FBX (binary 6.1+, ASCII 7.x) -> Rig, with three's FBXLoader prepared exactly as the capture
// reader prepares it (../formats/fbx.js: no DOM, no loader axis turn, unique node names), so
// a file that opens as a clip opens as a rig. FBXLoader already builds the skeleton, the skin
// clusters' bind matrices and SkinnedMeshes; its meshes are unindexed triangle corners, which
// are welded back into shared vertices here.

import { axisMatrix } from '../formats/fbx.js';
import { loadWithThree, toU8 } from '../formats/fbx-loader.js';
import { readFBXHeader } from '../formats/fbx-header.js';
import { RIG_LIMITS, rigError, tooManyVertices } from './limits.js';
import { rigFromScene } from './skin.js';

/** readFBXRig(bytes, { file, maxVertices }) -> { joints, mesh, warnings } */
export function readFBXRig(bytes, { file = '', maxVertices = RIG_LIMITS.maxVertices } = {}) {
  const u8 = toU8(bytes);
  const damaged = (e) => rigError('damaged', `is a damaged or unreadable FBX (${e.reason ?? e.message})`, file);
  let header, root;
  try {
    header = readFBXHeader(u8, file);
  } catch (e) {
    throw damaged(e);
  }
  // control points are at most the welded vertices: over the limit here is over it for sure
  const points = header.geometries.reduce((a, g) => a + g.vertices, 0);
  if (points > maxVertices) throw tooManyVertices(file, points, maxVertices);
  try {
    root = loadWithThree(u8, header, file);
  } catch (e) {
    throw damaged(e);
  }
  const names = new Map(header.models.map((m) => [m.id, m.name]));
  const unit = header.globals.UnitScaleFactor > 0 ? header.globals.UnitScaleFactor : 1;
  return rigFromScene(root, {
    file,
    isJoint: (o) => o.isBone === true,
    nameOf: (o) => names.get(o.ID) ?? o.name,
    axis: axisMatrix(header.globals),
    unitMeters: unit / 100, // UnitScaleFactor is centimetres per file unit
    maxVertices,
    merge: true,
  });
}

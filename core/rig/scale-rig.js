// The user's uniform and per-segment scale (--scale, --segment-scale) on a rig: the solver
// already multiplies them onto the rig's length targets, so the exported rig's bones must grow
// the same way. Each rig joint's rest offset is scaled by the factor of the capture bone it
// ends (its segment: spine, head, arms, legs; an unmapped joint takes the factor of the first
// mapped joint below it, else of its parent); the root's place is not scaled. The skin keeps
// its bind (mesh positions and inverse bind matrices), so the mesh stretches with the bones.

import { boneKind } from '../solver/body-model.js';
import { rigRestPose } from './rig.js';

/** scaleRig(rig, character, targetToSource, scale, segmentScale) -> a Rig (the same object when every factor is 1). */
export function scaleRig(rig, character, targetToSource, scale = 1, segmentScale = {}) {
  const factorOfSource = (s) => scale * (segmentScale[boneKind(character.joints, s).segment] ?? 1);
  const J = rig.joints.length;
  const kids = rig.joints.map(() => []);
  rig.joints.forEach((j, t) => {
    if (j.parent >= 0) kids[j.parent].push(t);
  });
  const below = new Array(J).fill(null); // factor of the first mapped joint at or below
  for (let t = J - 1; t >= 0; t--) {
    if (targetToSource[t] >= 0) below[t] = factorOfSource(targetToSource[t]);
    else below[t] = kids[t].map((c) => below[c]).find((x) => x !== null) ?? null;
  }
  const factor = new Float64Array(J);
  rig.joints.forEach((j, t) => {
    factor[t] = j.parent < 0 ? 1 : (below[t] ?? factor[j.parent] ?? scale);
  });
  if (factor.every((x) => Math.abs(x - 1) < 1e-12)) return rig;
  const joints = rig.joints.map((j, t) => ({
    ...j,
    restLocal: { ...j.restLocal, position: j.restLocal.position.map((x) => x * factor[t]) },
    restWorld: undefined,
  }));
  const scaled = { ...rig, joints };
  const rest = rigRestPose(scaled); // restWorld from the scaled offsets (rotations unchanged)
  joints.forEach((j, t) => {
    const position = [...rest.positions.subarray(3 * t, 3 * t + 3)];
    j.restWorld = { position, quaternion: rig.joints[t].restWorld.quaternion };
  });
  return scaled;
}

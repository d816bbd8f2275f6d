// The demo scene as the demo tests read it (core/test/demo*.test.js): the generated scene, its
// two characters' joint tracks in metres, and the geometry the checks use. Not a test file.
import assert from 'node:assert/strict';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { makeDemoScene } from '../demo/make-demo-scene.js';
import { forwardKinematics } from '../scene/fk.js';
import { cross, dot, length as len, madd, normalize as norm, sub } from '../demo/vec.js';

export { cross, dot, len, norm, sub };
export const add = (a, b, s = 1) => madd(a, b, s);
export const repo = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
export const scene = makeDemoScene();
export const [lead, follow] = scene.characters;

// ---- helpers --------------------------------------------------------------------------------
export function segDist(p, a, b) {
  const ab = sub(b, a),
    l2 = dot(ab, ab);
  const t = l2 > 0 ? Math.max(0, Math.min(1, dot(sub(p, a), ab) / l2)) : 0;
  return len(sub(p, add(a, ab, t)));
}
export const idx = (c, name) => {
  const i = c.joints.findIndex((j) => j.name === name);
  assert.ok(i >= 0, `no joint ${name}`);
  return i;
};

/** Per frame: positions[j] = [x,y,z] in metres, and world rotations (row-major 9 per joint). */
export function track(c) {
  const J = c.joints.length;
  const frames = [];
  for (let f = 0; f < c.frameCount; f++) {
    const R = new Float64Array(9 * J);
    const P = forwardKinematics(c, f, undefined, R);
    frames.push({
      p: c.joints.map((_, j) => [P[3 * j] * c.unitMeters, P[3 * j + 1] * c.unitMeters, P[3 * j + 2] * c.unitMeters]),
      R,
    });
  }
  return frames;
}
export const T = new Map([
  [lead, track(lead)],
  [follow, track(follow)],
]);
export const partnerOf = (c) => (c === lead ? follow : lead);
export const bones = (c) => c.joints.map((j, i) => [j.parent, i]).filter(([p]) => p >= 0);
/** Height of a character: top of the head over the feet in the offsets-only rest pose. */
export function restHeight(c) {
  const P = forwardKinematics({ ...c, motion: new Float64Array(c.channelCount), frameCount: 1 }, 0);
  let lo = Infinity,
    hi = -Infinity;
  for (let j = 0; j < c.joints.length; j++) {
    lo = Math.min(lo, P[3 * j + 1]);
    hi = Math.max(hi, P[3 * j + 1]);
  }
  return hi - lo;
}
export const fraction = (n, d) => n / d;

// The CMU hierarchy (joint -> parent), End Sites named <parent>_End.
export const CMU_PARENTS = {
  Hips: null,
  LHipJoint: 'Hips',
  LeftUpLeg: 'LHipJoint',
  LeftLeg: 'LeftUpLeg',
  LeftFoot: 'LeftLeg',
  LeftToeBase: 'LeftFoot',
  LeftToeBase_End: 'LeftToeBase',
  RHipJoint: 'Hips',
  RightUpLeg: 'RHipJoint',
  RightLeg: 'RightUpLeg',
  RightFoot: 'RightLeg',
  RightToeBase: 'RightFoot',
  RightToeBase_End: 'RightToeBase',
  LowerBack: 'Hips',
  Spine: 'LowerBack',
  Spine1: 'Spine',
  Neck: 'Spine1',
  Neck1: 'Neck',
  Head: 'Neck1',
  Head_End: 'Head',
  LeftShoulder: 'Spine1',
  LeftArm: 'LeftShoulder',
  LeftForeArm: 'LeftArm',
  LeftHand: 'LeftForeArm',
  LeftFingerBase: 'LeftHand',
  LeftHandIndex1: 'LeftFingerBase',
  LeftHandIndex1_End: 'LeftHandIndex1',
  LThumb: 'LeftHand',
  LThumb_End: 'LThumb',
  RightShoulder: 'Spine1',
  RightArm: 'RightShoulder',
  RightForeArm: 'RightArm',
  RightHand: 'RightForeArm',
  RightFingerBase: 'RightHand',
  RightHandIndex1: 'RightFingerBase',
  RightHandIndex1_End: 'RightHandIndex1',
  RThumb: 'RightHand',
  RThumb_End: 'RThumb',
};

// Unit detection: metres per file unit, chosen so the skeleton's rest size is human.

import { forwardKinematicsOfFrame } from './fk.js';

/** Candidate units: metres, centimetres, millimetres, inches, CMU's 1/0.45 inch. */
export const UNIT_CANDIDATES = [
  { name: 'm', meters: 1 },
  { name: 'cm', meters: 0.01 },
  { name: 'mm', meters: 0.001 },
  { name: 'inch', meters: 0.0254 },
  { name: 'cmu', meters: 0.0254 / 0.45 },
];

const HUMAN_SIZE_M = 1.7;

/** Largest extent (any axis) of the skeleton in its offsets-only rest pose, file units. */
export function restPoseExtent(character) {
  const frame = new Float64Array(character.channelCount);
  const p = forwardKinematicsOfFrame(character.joints, frame);
  let best = 0;
  for (let a = 0; a < 3; a++) {
    let lo = Infinity,
      hi = -Infinity;
    for (let j = 0; j < character.joints.length; j++) {
      lo = Math.min(lo, p[3 * j + a]);
      hi = Math.max(hi, p[3 * j + a]);
    }
    best = Math.max(best, hi - lo);
  }
  return best;
}

/** The candidate unit whose scaled rest extent is closest (in ratio) to a human's 1.7 m. */
export function detectUnitMeters(character) {
  const extent = restPoseExtent(character);
  if (!(extent > 0)) return 1;
  let best = UNIT_CANDIDATES[0],
    bestErr = Infinity;
  for (const u of UNIT_CANDIDATES) {
    const err = Math.abs(Math.log((extent * u.meters) / HUMAN_SIZE_M));
    if (err < bestErr) {
      bestErr = err;
      best = u;
    }
  }
  return best.meters;
}

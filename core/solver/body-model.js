// What a joint name says about the body: segment class (for per-segment scale), capsule
// radius and mass fraction of the bone that ends at the joint, and which joints are feet.
// Mass fractions follow Winter's anthropometric table (trunk 0.497, head+neck 0.081, upper
// arm 0.028, forearm 0.016, hand 0.006, thigh 0.100, shank 0.0465, foot 0.0145); radii are
// in metres for a 1.75 m adult and scale with the character.

export const SEGMENTS = ['spine', 'head', 'arms', 'legs'];

const RULES = [
  // [pattern on the child joint's name, segment, radius (m), mass fraction]
  [/(toe)/i, 'legs', 0.03, 0.004],
  [/(foot|ankle)/i, 'legs', 0.045, 0.0105],
  [/(upleg|thigh|hip(?!s))/i, 'legs', 0.075, 0.1],
  [/(leg|knee|shin|calf)/i, 'legs', 0.055, 0.0465],
  [/(thumb|finger|index|hand|wrist)/i, 'arms', 0.035, 0.006],
  [/(forearm|elbow)/i, 'arms', 0.045, 0.016],
  [/(arm|shoulder|clavicle|collar)/i, 'arms', 0.05, 0.028],
  [/(head|neck)/i, 'head', 0.08, 0.04],
  [/.*/, 'spine', 0.12, 0.12],
];

/** { segment, radius, mass } for the bone from parent joint to `joint` (End Sites: their parent's kind). */
export function boneKind(joints, jointIndex) {
  let j = joints[jointIndex];
  const endSite = j.isEndSite;
  if (endSite) j = joints[j.parent];
  for (const [re, segment, radius, mass] of RULES) {
    if (re.test(j.name)) {
      // an End Site segment (toe tip, head top, finger tip) is light and thin
      return endSite ? { segment, radius: radius * 0.8, mass: mass * 0.3 } : { segment, radius, mass };
    }
  }
  return { segment: 'spine', radius: 0.1, mass: 0.1 };
}

/** Indices of the ankle and toe joints of each foot, [{ ankle, toe }], matched by name. */
export function findFeet(joints) {
  const feet = [];
  for (const side of [/^(left|l)[_ ]?|[_ .]l$/i, /^(right|r)[_ ]?|[_ .]r$/i]) {
    const ankle = joints.findIndex(
      (j) => !j.isEndSite && side.test(j.name.replace(/(foot|ankle).*/i, '')) && /(foot|ankle)$/i.test(j.name),
    );
    if (ankle < 0) continue;
    const toe = joints.findIndex((j, i) => !j.isEndSite && j.parent === ankle && /toe/i.test(j.name) && i !== ankle);
    feet.push({ ankle, toe });
  }
  return feet;
}

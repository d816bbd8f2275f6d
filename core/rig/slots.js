// Canonical humanoid slots and the name rules that put a joint into one. One table: the
// mapping, the topology fallback and the tests all read it. A joint name is cut into tokens
// (namespace and DEF-/ORG- prefixes dropped, camelCase and _ . : - split), the side token
// (Left/L/l, Right/R/r: LeftArm, LThumb, L_Arm, upper_arm.L, upperarm_l, l_arm, leftUpperArm)
// is taken out, and the rest, lower-cased and joined, is matched against the rules in order.

/** Slots of one side (prefixed left/right: leftUpperArm) and of the trunk. */
export const SIDED_SLOTS = [
  'hipJoint',
  'thigh',
  'shin',
  'foot',
  'toe',
  'shoulder',
  'upperArm',
  'forearm',
  'hand',
  'fingerBase',
  'index1',
  'thumb1',
];
export const TRUNK_SLOTS = ['hips', 'spine', 'neck', 'head'];
/** Chain slots: several joints in a row (spine0, spine1, ... in the mapping). */
export const CHAIN_SLOTS = ['spine', 'neck'];
/** What a humanoid needs; a target without one of these is refused with its name. */
export const REQUIRED_SLOTS = [
  'hips',
  'spine',
  'head',
  'leftThigh',
  'rightThigh',
  'leftShin',
  'rightShin',
  'leftFoot',
  'rightFoot',
  'leftUpperArm',
  'rightUpperArm',
  'leftForearm',
  'rightForearm',
  'leftHand',
  'rightHand',
];

// [slot, pattern on the side-less base name]. The first match wins.
export const NAME_RULES = [
  ['hips', /^(hips?|pelvis)$/],
  ['hipJoint', /^hipjoint$/],
  ['thigh', /^(upleg|upperleg|thigh|legupper)$/],
  ['shin', /^(leg|lowerleg|calf|shin|knee|leglower)$/],
  ['foot', /^(foot|ankle)$/],
  ['toe', /^(toebase|toes?|ball|toe0?1)$/],
  ['shoulder', /^(shoulder|clavicle|collar|collarbone)$/],
  ['upperArm', /^(arm|upperarm|uparm|armupper)$/],
  ['forearm', /^(forearm|lowerarm|elbow|armlower)$/],
  ['hand', /^(hand|wrist)$/],
  ['fingerBase', /^fingerbase$/],
  ['index1', /^(handindex1|index0?1|indexproximal|fingerindex1)$/],
  ['thumb1', /^(thumb|handthumb1|thumb0?1|thumbmetacarpal|thumbproximal)$/],
  ['neck', /^neck\d*$/],
  ['head', /^head$/],
  ['spine', /^(lowerback|spine\d*|chest|upperchest|torso|abdomen)$/],
];

// Tokens that make a joint a helper: it follows its parent, whatever else its name says.
const HELPER_TOKENS = new Set([
  'twist',
  'roll',
  'ik',
  'pole',
  'target',
  'helper',
  'corrective',
  'socket',
  'attach',
  'weapon',
  'prop',
  'mch',
  'bend',
  'share',
]);
const FINGER_TOKENS = new Set(['index', 'middle', 'ring', 'pinky', 'little', 'finger', 'thumb']);
const END_TOKENS = new Set(['end', 'top', 'tip', 'nub']);
const DROP_TOKENS = new Set(['j', 'bip', 'c', 'def', 'org', 'jnt', 'bn']);

/** Tokens of a joint name, lower-cased. */
export function nameTokens(name) {
  const bare = name.replace(/^.*[:|]/, '').replace(/^(DEF|ORG)[-_.]/i, '');
  return bare
    .replace(/([a-z0-9])([A-Z])/g, '$1 $2')
    .replace(/([A-Z])([A-Z][a-z])/g, '$1 $2')
    .split(/[\s_.:\-|]+/)
    .filter(Boolean)
    .map((t) => t.toLowerCase());
}

/** { side: 'left'|'right'|null, base } of a joint name. */
export function splitSide(name) {
  const tokens = nameTokens(name).filter((t) => !DROP_TOKENS.has(t));
  let side = null;
  const rest = [];
  for (const t of tokens) {
    const s = t === 'left' || t === 'l' ? 'left' : t === 'right' || t === 'r' ? 'right' : null;
    if (s && side === null) side = s;
    else rest.push(t);
  }
  return { side, tokens: rest, base: rest.join('') };
}

export const slotName = (side, slot) => (side ? `${side}${slot[0].toUpperCase()}${slot.slice(1)}` : slot);

/**
 * classifyByName(joints) -> per joint { kind, slot, side, rule } with kind 'slot' (slot is the
 * canonical slot, chains not yet numbered), 'end' (a leaf tip: head top, toe end), 'helper',
 * 'finger' or 'unknown'. joints: [{ name, parent }], parents first.
 */
export function classifyByName(joints) {
  const hasChild = joints.map(() => false);
  // End Site children do not count: a BVH's HeadTop_End JOINT with an End Site is still a tip
  joints.forEach((j) => {
    if (j.parent >= 0 && !j.isEndSite) hasChild[j.parent] = true;
  });
  return joints.map((j, i) => {
    const { side, tokens, base } = splitSide(j.name);
    if (tokens.some((t) => HELPER_TOKENS.has(t))) return { kind: 'helper', rule: 'twist/roll/helper name' };
    const tip = !hasChild[i] && (j.isEndSite || END_TOKENS.has(tokens[tokens.length - 1]));
    if (tip) return { kind: 'end', rule: 'end/tip leaf name' };
    for (const [slot, re] of NAME_RULES) {
      if (!re.test(base)) continue;
      const sided = SIDED_SLOTS.includes(slot);
      if (sided && !side) return { kind: 'unknown', rule: `${slot} name without a side` };
      if (!sided && side) continue;
      return { kind: 'slot', slot: slotName(sided ? side : null, slot), side: sided ? side : null, rule: `name ${re}` };
    }
    const finger = tokens.some((t) => FINGER_TOKENS.has(t) || /^(index|middle|ring|pinky|thumb)\d/.test(t));
    if (finger) return { kind: 'finger', rule: 'finger name' };
    return { kind: 'unknown', rule: 'no name rule' };
  });
}

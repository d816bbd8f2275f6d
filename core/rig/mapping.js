// Joint mapping from a capture character (the solver's source) onto a user's rig: per target
// joint the source joint it follows, or null, and why. Both skeletons are put into canonical
// humanoid slots (slots.js: by name; topology.js: by hierarchy and rest pose when names fail)
// and joined slot by slot; chains of different joint counts (a spine of 2 vs 3) map their ends
// and leave the joints in between to be distributed. See README.md "Mapping".
//
//   mapping = { format: 'duet-mapping/1', source, target,
//               joints: { targetJointName: { source: sourceJointName | null, slot, reason } } }

import { classifyByName, CHAIN_SLOTS, REQUIRED_SLOTS } from './slots.js';
import { topologySlots } from './topology.js';
import { checkRig, rigFromCharacter, rigRestPose } from './rig.js';

export const MAPPING_FORMAT = 'duet-mapping/1';

const ancestorsOf = (joints, j) => {
  const a = new Set();
  for (let p = joints[j].parent; p >= 0; p = joints[p].parent) a.add(p);
  return a;
};

/**
 * classifySkeleton(joints, positions) -> { slots: { slot: joint }, chains: { spine, neck },
 * ends: { slotEnd: joint }, kinds, reasons }. Throws naming the missing slots of a skeleton
 * that is not a humanoid.
 */
export function classifySkeleton(joints, positions, label = 'skeleton') {
  const byName = classifyByName(joints);
  const slots = {},
    chains = { spine: [], neck: [] },
    reasons = {};
  byName.forEach((c, j) => {
    if (c.kind !== 'slot') return;
    if (CHAIN_SLOTS.includes(c.slot)) {
      chains[c.slot].push(j);
      reasons[j] = c.rule;
      return;
    }
    if (slots[c.slot] === undefined) {
      slots[c.slot] = j;
      reasons[j] = c.rule;
    }
  });
  const missing = () =>
    REQUIRED_SLOTS.filter((s) => (CHAIN_SLOTS.includes(s) ? !chains[s].length : slots[s] === undefined));
  let topo = null;
  if (missing().length || !chains.neck.length) {
    topo = topologySlots(joints, positions);
    const taken = new Set(Object.values(slots));
    for (const [slot, j] of Object.entries(topo.slots)) {
      if (slots[slot] !== undefined) continue;
      if (taken.has(j) && slot !== 'hips' && slot !== 'head') continue;
      // a topology slot wins over a name chain (Rigify calls its hips and neck "spine")
      for (const ch of CHAIN_SLOTS) chains[ch] = chains[ch].filter((x) => x !== j);
      slots[slot] = j;
      reasons[j] = topo.reasons[j];
      taken.add(j);
    }
    if (!chains.spine.length) chains.spine = topo.chains.spine.filter((j) => !taken.has(j));
    if (!chains.neck.length && slots.head !== undefined) {
      chains.neck = topo.chains.neck.filter((j) => !taken.has(j));
      for (const j of chains.neck) reasons[j] = topo.reasons[j];
      chains.spine = chains.spine.filter((j) => !chains.neck.includes(j));
    }
    for (const ch of CHAIN_SLOTS) for (const j of chains[ch]) reasons[j] ??= topo.reasons[j];
  }
  // a chain only holds joints between the hips and the head
  if (slots.hips !== undefined) {
    for (const ch of CHAIN_SLOTS) chains[ch] = chains[ch].filter((j) => ancestorsOf(joints, j).has(slots.hips));
  }
  const lacking = missing();
  if (lacking.length) {
    const why = topo?.missing.length ? ` (${topo.missing.join('; ')})` : '';
    throw new Error(`${label} is not a humanoid skeleton: found no ${lacking.join(', ')} by name or topology${why}`);
  }
  const slotOf = new Map(Object.entries(slots).map(([s, j]) => [j, s]));
  CHAIN_SLOTS.forEach((ch) => chains[ch].forEach((j, k) => slotOf.set(j, `${ch}${k}`)));
  const ends = {};
  byName.forEach((c, j) => {
    const p = joints[j].parent;
    if (c.kind === 'end' && p >= 0 && slotOf.has(p) && !slotOf.has(j)) {
      const parentSlot = CHAIN_SLOTS.some((ch) => chains[ch].includes(p)) ? null : slotOf.get(p);
      if (parentSlot && ends[`${parentSlot}End`] === undefined) {
        ends[`${parentSlot}End`] = j;
        reasons[j] = `end of ${parentSlot}`;
      }
    }
  });
  return { slots, chains, ends, kinds: byName, reasons };
}

/** Per joint: is it at its parent's place in the rest pose (CMU's LowerBack, Neck, LeftShoulder)? */
function coincidentWithParent(rig, positions) {
  let lo = Infinity,
    hi = -Infinity;
  for (let i = 1; i < positions.length; i += 3) {
    lo = Math.min(lo, positions[i]);
    hi = Math.max(hi, positions[i]);
  }
  const tiny = 1e-3 * Math.max(hi - lo, 1e-6);
  return rig.joints.map(
    (j, i) =>
      j.parent >= 0 &&
      Math.hypot(
        positions[3 * i] - positions[3 * j.parent],
        positions[3 * i + 1] - positions[3 * j.parent + 1],
        positions[3 * i + 2] - positions[3 * j.parent + 2],
      ) < tiny,
  );
}

/**
 * Pairs a target chain with the source's. Equal chains (same joints at the same places) map one
 * to one. Otherwise joints at their parent's place are left out on both sides (a zero-length
 * source bone cannot carry a target bone's length), equal remaining counts map one to one, and
 * else the chain ends are mapped (a chain of one joint: the end, where branches leave) and the
 * joints between them distributed (null).
 */
function pairChain(ch, tc, sc, tZero, sZero, reasons, setPair) {
  const same = tc.length === sc.length && tc.every((t, k) => tZero[t] === sZero[sc[k]]);
  const dt = same ? tc : tc.filter((t) => !tZero[t]);
  const ds = same ? sc : sc.filter((s) => !sZero[s]);
  tc.forEach((t) => {
    const k = dt.indexOf(t),
      slot = `${ch}${tc.indexOf(t)}`;
    if (!ds.length) return setPair(t, -1, slot, `${ch} chain: no source chain, follows parent`);
    if (k < 0) return setPair(t, -1, slot, `${ch} chain: at its parent's place, follows parent`);
    const counts = `${dt.length} vs ${ds.length} joints`;
    if (dt.length === ds.length)
      return setPair(t, ds[k], slot, `${ch} chain joint ${k + 1} of ${dt.length}: ${reasons[t]}`);
    // the end first: a one-joint chain is where the chain's branches leave (Rigify's chest)
    if (k === dt.length - 1) return setPair(t, ds[ds.length - 1], slot, `${ch} chain end (${counts}): ${reasons[t]}`);
    if (k === 0) return setPair(t, ds[0], slot, `${ch} chain start (${counts}): ${reasons[t]}`);
    return setPair(t, -1, slot, `${ch} chain: distributed between the chain ends (${counts})`);
  });
}

/** autoMap(sourceCharacter, rig) -> mapping (plain JSON; the format --map reads). */
export function autoMap(sourceCharacter, rig) {
  checkRig(rig);
  const src = rigFromCharacter(sourceCharacter);
  const sRest = rigRestPose(src).positions,
    tRest = rigRestPose(rig).positions;
  const S = classifySkeleton(src.joints, sRest, `the source ${sourceCharacter.name}`);
  const T = classifySkeleton(rig.joints, tRest, `the target ${rig.name}`);
  const entry = rig.joints.map(() => null);
  const setPair = (t, s, slot, reason) => {
    entry[t] = { source: s >= 0 ? src.joints[s].name : null, slot, reason };
  };
  const bySlot = (targetSlots, sourceSlots) => {
    for (const [slot, t] of Object.entries(targetSlots)) {
      const s = sourceSlots[slot];
      const reason = s === undefined ? `${slot}: no source joint, follows parent` : `${slot}: ${T.reasons[t]}`;
      setPair(t, s ?? -1, slot, reason);
    }
  };
  bySlot(T.slots, S.slots);
  const tZero = coincidentWithParent(rig, tRest),
    sZero = coincidentWithParent(src, sRest);
  for (const ch of CHAIN_SLOTS) pairChain(ch, T.chains[ch], S.chains[ch], tZero, sZero, T.reasons, setPair);
  bySlot(T.ends, S.ends);
  const aboveHips = ancestorsOf(rig.joints, T.slots.hips);
  const KIND_REASON = {
    helper: 'twist/roll/helper bone: follows parent',
    finger: 'finger: follows parent',
    end: 'end/tip: follows parent',
    unknown: 'no slot: follows parent',
    slot: 'second joint of its slot: follows parent',
  };
  rig.joints.forEach((j, t) => {
    if (entry[t]) return;
    const reason = aboveHips.has(t) ? 'above the hips: keeps its rest' : KIND_REASON[T.kinds[t].kind];
    entry[t] = { source: null, slot: null, reason };
  });
  const joints = {};
  rig.joints.forEach((j, t) => {
    joints[j.name] = entry[t];
  });
  return { format: MAPPING_FORMAT, source: sourceCharacter.name, target: rig.name, joints };
}

/**
 * validateMapping(mapping, sourceCharacter, rig) -> Int32Array: per target joint the source
 * joint index, -1 for none. Throws one error naming every joint that does not exist, a mapping
 * that leaves the source root out, and mapped pairs whose parent/child order is reversed.
 */
export function validateMapping(mapping, sourceCharacter, rig) {
  checkRig(rig);
  if (!mapping || typeof mapping !== 'object' || typeof mapping.joints !== 'object' || !mapping.joints) {
    throw new Error('a mapping is { joints: { targetJoint: { source: sourceJoint | null } } }');
  }
  const srcIndex = new Map(sourceCharacter.joints.map((j, i) => [j.name, i]));
  const tgtIndex = new Map(rig.joints.map((j, i) => [j.name, i]));
  const problems = [];
  const out = new Int32Array(rig.joints.length).fill(-1);
  for (const [name, e] of Object.entries(mapping.joints)) {
    const t = tgtIndex.get(name);
    if (t === undefined) {
      problems.push(`no target joint '${name}' in ${rig.name}`);
      continue;
    }
    const s = typeof e === 'string' || e === null ? e : e?.source;
    if (s === null || s === undefined) continue;
    if (!srcIndex.has(s)) {
      problems.push(`no source joint '${s}' in ${sourceCharacter.name} (mapped from '${name}')`);
      continue;
    }
    out[t] = srcIndex.get(s);
  }
  if (!problems.length) {
    const root = sourceCharacter.joints.findIndex((j) => j.parent < 0);
    const rootName = sourceCharacter.joints[root].name;
    if (!out.includes(root)) problems.push(`no target joint is mapped to the source root '${rootName}'`);
    const srcAnc = (s) => ancestorsOf(sourceCharacter.joints, s);
    rig.joints.forEach((j, t) => {
      if (out[t] < 0) return;
      for (let p = j.parent; p >= 0; p = rig.joints[p].parent) {
        if (out[p] < 0) continue;
        if (out[p] !== out[t] && !srcAnc(out[t]).has(out[p])) {
          const pair = (x) => `'${rig.joints[x].name}' -> '${sourceCharacter.joints[out[x]].name}'`;
          problems.push(`${pair(p)} is not above ${pair(t)} in the source`);
        }
        break;
      }
    });
  }
  if (problems.length) throw new Error(`bad mapping: ${problems.join('; ')}`);
  return out;
}

// The performers' target characters (issue #11), as plain data: per scene character either
// null ("scaled copy", today's behaviour) or a target built from the user's rig file:
//   { key, file, bytes: Uint8Array, rig (core/rig Rig), auto (autoMap's mapping), mapping (as
//     edited), targetToSource: Int32Array | null, mappingError: string | null }
// A mapping the user broke (validateMapping refuses it) is kept for editing but not solved
// with: that performer is solved as a scaled copy until it is fixed. No React, no drawing.
import { validateMapping } from '../../../core/rig/mapping.js';
import { rigRestPose } from '../../../core/rig/rig.js';

/** What autoMap needs of a capture character (the worker gets no motion). */
export function sourceOfCharacter(ch) {
  const { name, joints, unitMeters, channelCount, source } = ch;
  return { name, joints, unitMeters, channelCount, source };
}

/** The mapping checked against the two skeletons: targetToSource, or the reason it cannot be used. */
export function withMapping(target, character, mapping) {
  try {
    return { ...target, mapping, targetToSource: validateMapping(mapping, character, target.rig), mappingError: null };
  } catch (e) {
    return { ...target, mapping, targetToSource: null, mappingError: e?.message ?? String(e) };
  }
}

/** One entry changed by hand: target joint `joint` now follows source joint `source` (null: unmapped). */
export function editMapping(target, character, joint, source) {
  const old = target.mapping.joints[joint] ?? { slot: null };
  const entry = { ...old, source: source || null, reason: source ? 'set by hand' : 'unmapped by hand' };
  return withMapping(target, character, { ...target.mapping, joints: { ...target.mapping.joints, [joint]: entry } });
}

/**
 * The target with the document's hand edits (core/editor/document.js mappings[c]) over its
 * loaded mapping; edits made on another rig (another key) do not apply.
 */
export function withHandEdits(target, character, edits) {
  if (!target || !edits || edits.rig !== target.key) return target;
  return Object.entries(edits.joints).reduce((t, [joint, source]) => editMapping(t, character, joint, source), target);
}

/** buildSolverInput's `targets`: one per character, only where the mapping can be used. */
export function solverTargets(targets) {
  return targets.map((t) => (t?.targetToSource ? { rig: t.rig, targetToSource: t.targetToSource } : null));
}

/** A key that changes whenever what the solver gets from the targets changes. */
export function targetsKey(targets) {
  return targets.map((t) => (t?.targetToSource ? `${t.key}:${Array.from(t.targetToSource).join(',')}` : '-')).join('|');
}

/** Rows of the mapping table (End Sites left out: they have no bone), filtered by a search text. */
export function mappingRows(target, query = '') {
  const q = query.trim().toLowerCase();
  return target.rig.joints
    .map((j, index) => {
      const e = target.mapping.joints[j.name] ?? {};
      const auto = target.auto.joints[j.name]?.source ?? null;
      return {
        index,
        joint: j.name,
        source: e.source ?? null,
        slot: e.slot ?? null,
        reason: e.reason ?? '',
        edited: (e.source ?? null) !== auto,
        isEndSite: !!j.isEndSite,
      };
    })
    .filter(
      (r) =>
        !r.isEndSite && (!q || r.joint.toLowerCase().includes(q) || (r.source ?? 'unmapped').toLowerCase().includes(q)),
    );
}

// Chains by slot name: the same colour on both skeletons shows what follows what.
export const CHAIN_COLORS = {
  leftArm: '#3fb950',
  rightArm: '#f0883e',
  leftLeg: '#58a6ff',
  rightLeg: '#d2a8ff',
  trunk: '#e3b341',
};
export function chainOf(slot) {
  if (!slot) return null;
  const side = slot.startsWith('left') ? 'left' : slot.startsWith('right') ? 'right' : null;
  if (side && /(Shoulder|UpperArm|Forearm|Hand|fingerBase|index|thumb)/i.test(slot)) return `${side}Arm`;
  if (side) return `${side}Leg`;
  return 'trunk';
}

/**
 * Colours of the mapped chains on both skeletons: { target: per rig joint, source: per capture
 * joint } (a hex colour or null for unmapped). A capture joint takes the colour of the target
 * joint that follows it.
 */
export function chainColors(target, character) {
  const src = new Map(character.joints.map((j, i) => [j.name, i]));
  const targetColors = target.rig.joints.map(() => null);
  const sourceColors = character.joints.map(() => null);
  target.rig.joints.forEach((j, t) => {
    const e = target.mapping.joints[j.name];
    if (!e?.source || !src.has(e.source)) return;
    const color = CHAIN_COLORS[chainOf(e.slot) ?? 'trunk'];
    targetColors[t] = color;
    sourceColors[src.get(e.source)] ??= color;
  });
  return { target: targetColors, source: sourceColors };
}

/**
 * The target's rest pose placed where the capture character stands at its first frame: its
 * hips over the capture's, its feet on the floor, turned to the capture's heading (a rig faces
 * +Z with its left at +X; the capture's heading comes from its mapped thighs).
 * sourceFrame0: the capture's joint positions at frame 0 (metres, 3 per joint). -> Float32Array(3J)
 */
export function alignedRestPose(target, character, sourceFrame0, floorY = 0) {
  const rig = target.rig,
    P = rigRestPose(rig).positions,
    J = rig.joints.length;
  const src = new Map(character.joints.map((j, i) => [j.name, i]));
  const bySlot = {};
  rig.joints.forEach((j, t) => {
    const e = target.mapping.joints[j.name];
    if (e?.slot) bySlot[e.slot] = { t, s: src.get(e.source) };
  });
  const at = (A, i) => [A[3 * i], A[3 * i + 1], A[3 * i + 2]];
  const hips = bySlot.hips ?? { t: 0, s: 0 };
  let yaw = 0;
  const l = bySlot.leftThigh?.s,
    r = bySlot.rightThigh?.s;
  if (l !== undefined && r !== undefined) {
    const left = at(sourceFrame0, l),
      right = at(sourceFrame0, r);
    const ax = left[0] - right[0],
      az = left[2] - right[2];
    // forward = left x up = (-az, 0, ax) in a Y-up frame; the rig's forward is +Z (yaw 0)
    yaw = Math.atan2(-az, ax);
  }
  let low = Infinity;
  for (let t = 0; t < J; t++) low = Math.min(low, P[3 * t + 1]);
  const h = at(P, hips.t),
    c = hips.s !== undefined ? at(sourceFrame0, hips.s) : [0, 0, 0];
  const cos = Math.cos(yaw),
    sin = Math.sin(yaw),
    out = new Float32Array(3 * J);
  for (let t = 0; t < J; t++) {
    const x = P[3 * t] - h[0],
      z = P[3 * t + 2] - h[2];
    out[3 * t] = c[0] + cos * x + sin * z;
    out[3 * t + 1] = P[3 * t + 1] - low + floorY;
    out[3 * t + 2] = c[2] - sin * x + cos * z;
  }
  return out;
}

/** What a share stores of the targets (the rig files are uploaded with the clips). */
export function sharedTargets(targets) {
  return targets.map((t) =>
    t
      ? {
          file: t.file,
          mapping: {
            format: t.mapping.format,
            source: t.mapping.source,
            target: t.mapping.target,
            joints: Object.fromEntries(Object.entries(t.mapping.joints).map(([k, e]) => [k, e.source ?? null])),
          },
        }
      : null,
  );
}

/** A shared mapping (target joint -> source joint or null) over the auto one, for the entries it names. */
export function mappingFromShare(auto, shared) {
  const joints = { ...auto.joints };
  for (const [name, source] of Object.entries(shared?.joints ?? {})) {
    if (!joints[name]) continue;
    const s = typeof source === 'string' ? source : null;
    if (s === (joints[name].source ?? null)) continue;
    joints[name] = { ...joints[name], source: s, reason: s ? 'set by hand' : 'unmapped by hand' };
  }
  return { ...auto, joints };
}

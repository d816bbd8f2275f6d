// The topology fallback of the joint mapping: humanoid slots from the hierarchy and the rest
// pose alone (for rigs named bone0..N or in a language the name rules do not know). The hips
// are the shallowest joint with two branches reaching down (legs) and one reaching up (spine);
// the chest is where two branches leave the spine sideways (arms); limbs are then read by
// depth along each branch, the side from the rest pose (left = up x forward, forward from the
// feet's toes, +Z when the feet say nothing).

import { childrenOf, depthsOf } from './rig.js';

const REACH = 0.25; // share of the height a leg must reach below / the spine above the hips
const LATERAL = 0.08; // share of the height an arm branch must reach sideways from the chest
const COINCIDENT = 0.01; // share of the height under which two joints are the same point

/**
 * topologySlots(joints, positions) -> { slots: { slotName: joint }, chains: { spine: [..],
 * neck: [..] }, reasons: { joint: text }, missing: [text] }. positions: Float64Array(3J) rest.
 */
export function topologySlots(joints, positions) {
  const J = joints.length;
  const kids = childrenOf(joints);
  const y = (i) => positions[3 * i + 1];
  const at = (i) => [positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]];
  const dist = (a, b) => Math.hypot(...at(a).map((v, k) => v - at(b)[k]));
  let lo = Infinity,
    hi = -Infinity;
  for (let i = 0; i < J; i++) {
    lo = Math.min(lo, y(i));
    hi = Math.max(hi, y(i));
  }
  const H = Math.max(hi - lo, 1e-6);
  const sub = joints.map((_, i) => ({ lo: y(i), hi: y(i) }));
  for (let i = J - 1; i >= 0; i--) {
    const p = joints[i].parent;
    if (p >= 0) {
      sub[p].lo = Math.min(sub[p].lo, sub[i].lo);
      sub[p].hi = Math.max(sub[p].hi, sub[i].hi);
    }
  }
  const out = { slots: {}, chains: { spine: [], neck: [] }, reasons: {}, missing: [] };
  const put = (slot, j, why) => {
    if (j === undefined || j < 0) return;
    out.slots[slot] = j;
    out.reasons[j] = `topology: ${why}`;
  };

  const depth = depthsOf(joints);
  const hipsCandidates = joints
    .map((_, h) => h)
    .filter((h) => {
      const legs = kids[h].filter((c) => sub[c].lo < y(h) - REACH * H).length;
      const up = kids[h].some((c) => sub[c].hi > y(h) + REACH * H);
      return legs >= 2 && up;
    })
    .sort((a, b) => depth[a] - depth[b]);
  if (!hipsCandidates.length) {
    out.missing.push('no joint is the root of two leg chains and a spine');
    return out;
  }
  const hips = hipsCandidates[0];
  put('hips', hips, 'root of the two leg chains and the spine');
  const legRoots = kids[hips]
    .filter((c) => sub[c].lo < y(hips) - REACH * H)
    .sort((a, b) => sub[a].lo - sub[b].lo)
    .slice(0, 2);
  const spineRoot = kids[hips].filter((c) => !legRoots.includes(c)).sort((a, b) => sub[b].hi - sub[a].hi)[0];

  // a path down a branch: at each joint the child whose subtree reaches lowest (legs), highest
  // (spine) or farthest from `from` (arms)
  const pathFrom = (start, score) => {
    const path = [start];
    for (let j = start; kids[j].length;) {
      j = kids[j].reduce((b, c) => (score(c) > score(b) ? c : b));
      path.push(j);
    }
    return path;
  };
  const legPaths = legRoots.map((r) => pathFrom(r, (c) => -sub[c].lo));
  // forward from the feet: the last joint of each leg path minus the one two before (toe - ankle)
  let fx = 0,
    fz = 0;
  for (const p of legPaths) {
    if (p.length < 3) continue;
    const a = at(p[p.length - 3]),
      b = at(p[p.length - 1]);
    fx += b[0] - a[0];
    fz += b[2] - a[2];
  }
  const fn = Math.hypot(fx, fz);
  if (fn < 0.02 * H) {
    fx = 0;
    fz = 1;
  } else {
    fx /= fn;
    fz /= fn;
  }
  const lateral = (i, from) =>
    (positions[3 * i] - positions[3 * from]) * fz - (positions[3 * i + 2] - positions[3 * from + 2]) * fx;

  for (const p of legPaths) {
    const side = lateral(p[1] ?? p[0], hips) >= 0 ? 'left' : 'right';
    const S = side;
    let k = 0;
    if (dist(p[0], hips) < COINCIDENT * H && p.length > 4) {
      put(`${S}HipJoint`, p[k++], `${side} leg chain, at the hips`);
    }
    ['Thigh', 'Shin', 'Foot', 'Toe'].forEach((name, n) => {
      put(`${S}${name}`, p[k + n], `${side} leg chain, joint ${n + 1}`);
    });
  }

  const spinePath = spineRoot === undefined ? [] : pathFrom(spineRoot, (c) => sub[c].hi);
  const sideBranches = (j) => kids[j].filter((c) => !spinePath.includes(c));
  const reach = (c, from) => {
    let best = 0;
    const stack = [c];
    while (stack.length) {
      const i = stack.pop();
      best = Math.max(best, Math.abs(lateral(i, from)));
      stack.push(...kids[i]);
    }
    return best;
  };
  const chestAt = spinePath.findIndex((j) => sideBranches(j).filter((c) => reach(c, j) > LATERAL * H).length >= 2);
  if (chestAt < 0) {
    out.missing.push('no spine joint with two arms');
    return out;
  }
  const chest = spinePath[chestAt];
  out.chains.spine = spinePath.slice(0, chestAt + 1);
  for (const j of out.chains.spine) out.reasons[j] = 'topology: spine, from the hips up to where the arms branch';
  const above = spinePath.slice(chestAt + 1);
  if (above.length) {
    const last = above[above.length - 1];
    // a head-top leaf: an End Site, or clearly longer than the segment below it (the skull)
    const prev = above[above.length - 2] ?? chest;
    const below = joints[prev].parent >= 0 ? dist(prev, joints[prev].parent) : 0;
    const tip = above.length >= 2 && !kids[last].length && (joints[last].isEndSite || dist(last, prev) > 1.5 * below);
    const head = tip ? above[above.length - 2] : last;
    put('head', head, 'top of the spine path');
    out.chains.neck = above.slice(0, above.indexOf(head));
    for (const j of out.chains.neck) out.reasons[j] = 'topology: neck, between the arms and the head';
  }
  const far = (from) => (c) => {
    let best = 0;
    const stack = [c];
    while (stack.length) {
      const i = stack.pop();
      best = Math.max(best, dist(i, from));
      stack.push(...kids[i]);
    }
    return best;
  };
  for (const root of sideBranches(chest).filter((c) => reach(c, chest) > LATERAL * H)) {
    const p = pathFrom(root, far(chest));
    const tipLateral = p.map((i) => lateral(i, chest)).reduce((a, b) => (Math.abs(b) > Math.abs(a) ? b : a), 0);
    const S = tipLateral >= 0 ? 'left' : 'right';
    ['Shoulder', 'UpperArm', 'Forearm', 'Hand'].forEach((name, n) => {
      put(`${S}${name}`, p[n], `${S} arm chain, joint ${n + 1}`);
    });
  }
  return out;
}

// Capsule radii of the solver's bones from a rig's skinned mesh: for the rig segment a capture
// bone maps to (lengths.js), the rest-pose vertices whose strongest joint is the segment's own
// bone (the joint whose bone ends at the segment's lower joint, the unmapped joints between
// them and their twist/helper children; a branching joint such as the chest only when nothing
// else is left) and the median of their distances to the segment. Half the skin of a tube lies
// inside the median distance: robust to a few far vertices (a hand weighted to the forearm).

const MIN_VERTICES = 8; // fewer skin vertices than this say nothing about a bone's thickness

function segmentDistance(p, a, b) {
  const d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
    w = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
  const L = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const t = L > 1e-12 ? Math.min(1, Math.max(0, (w[0] * d[0] + w[1] * d[1] + w[2] * d[2]) / L)) : 0;
  return Math.hypot(w[0] - t * d[0], w[1] - t * d[1], w[2] - t * d[2]);
}

/**
 * meshRadii(rig, targetToSource, segments) -> Array (per segment index) of a radius in metres or
 * null (no mesh, no pair, too few vertices). segments: rigLengthTargets(...).segments.
 */
export function meshRadii(rig, targetToSource, segments) {
  const m = rig.mesh;
  if (!m) return segments.map(() => null);
  const J = rig.joints.length,
    N = m.positions.length / 3;
  const kids = rig.joints.map(() => []);
  rig.joints.forEach((j, t) => {
    if (j.parent >= 0) kids[j.parent].push(t);
  });
  const mappedBelow = new Array(J).fill(false);
  for (let t = J - 1; t >= 0; t--) {
    if (targetToSource[t] >= 0) mappedBelow[t] = true;
    const p = rig.joints[t].parent;
    if (p >= 0 && mappedBelow[t]) mappedBelow[p] = true;
  }
  // each vertex's strongest joint
  const owner = new Int32Array(N);
  for (let v = 0; v < N; v++) {
    let best = 0;
    for (let k = 1; k < 4; k++) if (m.skinWeight[4 * v + k] > m.skinWeight[4 * v + best]) best = k;
    owner[v] = m.skinIndex[4 * v + best];
  }
  const byJoint = rig.joints.map(() => []);
  for (let v = 0; v < N; v++) byJoint[owner[v]].push(v);
  const P = rig.joints.map((j) => j.restWorld.position);
  return segments.map((s) => {
    if (!s.pair) return null;
    const [tU, tD] = s.pair;
    const path = [];
    for (let x = rig.joints[tD].parent; x >= 0; x = rig.joints[x].parent) {
      path.push(x);
      if (x === tU) break;
    }
    const branching = (x) => kids[x].filter((c) => mappedBelow[c]).length > 1;
    let own = path.filter((x) => !branching(x));
    if (!own.length) own = path;
    const joints = new Set(own);
    for (const x of own) for (const c of kids[x]) if (!mappedBelow[c]) joints.add(c); // twist / helper children
    const dists = [];
    for (const x of joints) {
      for (const v of byJoint[x]) {
        dists.push(segmentDistance([m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]], P[tU], P[tD]));
      }
    }
    if (dists.length < MIN_VERTICES) return null;
    dists.sort((a, b) => a - b);
    return dists[Math.floor(dists.length / 2)];
  });
}

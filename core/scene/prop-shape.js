// A prop's shape from its mesh (issue 18): the convex hull of its vertices (three's ConvexHull) as
// planes, and a few dozen sample points spread over the hull's surface by farthest-point sampling,
// after the box's 8 corners (the solver's Prop wants them first: they carry the prop's frame).
// Props without a mesh (a BVH root) keep the box's 26 lattice points and collide as a box.
//
// Planes are kept in the box's fractions s in [0, 1]^3 (s_k = (x_k - min_k) / (max_k - min_k), x
// in the prop's own frame): a . s <= b. The solver turns them into metres from the corners it
// solves, so a prop scaled with a character keeps its hull without another file.
import { ConvexHull } from 'three/addons/math/ConvexHull.js';
import { Vector3 } from 'three';

export const MESH_SAMPLE_POINTS = 32; // corners included: "its mesh vertices decimated to a few dozen"
const FLAT_M = 1e-3; // a mesh thinner than this on an axis spans no volume: its (grown) box stands in
const COPLANAR = 1e-6; // normals (unit) and offsets (metres) this close are one face of the hull

/** The box's 8 corners, corner k at +x if bit 0, +y if bit 1, +z if bit 2 (flat, local). */
export function boxCorners(box) {
  const out = [];
  for (let c = 0; c < 8; c++) for (let k = 0; k < 3; k++) out.push((c >> k) & 1 ? box.max[k] : box.min[k]);
  return out;
}

function hullOf(vertices) {
  const points = [];
  for (let i = 0; i < vertices.length; i += 3) points.push(new Vector3(vertices[i], vertices[i + 1], vertices[i + 2]));
  try {
    return new ConvexHull().setFromPoints(points);
  } catch {
    return null; // flat or degenerate (a wall drawn as a plane): the box stands in for it
  }
}

/** Hull planes n . x <= h (local metres) -> a . s <= b in box fractions; coplanar faces merged. */
function fractionPlanes(faces, box) {
  const planes = [];
  for (const f of faces) {
    const n = [f.normal.x, f.normal.y, f.normal.z],
      h = f.constant;
    if (
      planes.some(
        (p) => Math.hypot(p.n[0] - n[0], p.n[1] - n[1], p.n[2] - n[2]) < COPLANAR && Math.abs(p.h - h) < COPLANAR,
      )
    )
      continue;
    planes.push({ n, h });
  }
  const out = [];
  for (const { n, h } of planes) {
    // x_k = min_k + s_k L_k: n . x = sum n_k L_k s_k + n . min
    const L = [0, 1, 2].map((k) => box.max[k] - box.min[k]);
    out.push(n[0] * L[0], n[1] * L[1], n[2] * L[2], h - (n[0] * box.min[0] + n[1] * box.min[1] + n[2] * box.min[2]));
  }
  return Float64Array.from(out);
}

// the hull's vertices, edge midpoints and face centroids: where sample points may go
function surfaceCandidates(faces) {
  const out = [];
  for (const f of faces) {
    let e = f.edge;
    do {
      const a = e.tail().point,
        b = e.head().point;
      out.push([a.x, a.y, a.z], [(a.x + b.x) / 2, (a.y + b.y) / 2, (a.z + b.z) / 2]);
      e = e.next;
    } while (e !== f.edge);
    out.push([f.midpoint.x, f.midpoint.y, f.midpoint.z]);
  }
  return out;
}

/** farthestPoints(seeds, candidates, n) -> seeds then candidates, each the farthest from those before it. */
export function farthestPoints(seeds, candidates, n) {
  const chosen = seeds.map((p) => [...p]);
  const gap = candidates.map((c) => Math.min(...chosen.map((p) => Math.hypot(c[0] - p[0], c[1] - p[1], c[2] - p[2]))));
  while (chosen.length < n) {
    let best = -1;
    for (let i = 0; i < candidates.length; i++) if (best < 0 || gap[i] > gap[best]) best = i;
    if (best < 0 || gap[best] < 1e-4) break; // every candidate already has a point within 0.1 mm
    const p = candidates[best];
    chosen.push([...p]);
    for (let i = 0; i < candidates.length; i++)
      gap[i] = Math.min(gap[i], Math.hypot(candidates[i][0] - p[0], candidates[i][1] - p[1], candidates[i][2] - p[2]));
  }
  return chosen;
}

/**
 * meshShape(vertices, box) -> { samples, hull } | null: samples Float64Array(n * 3), the box's
 * corners then up to MESH_SAMPLE_POINTS - 8 points of the hull's surface; hull Float64Array(planes * 4),
 * a . s <= b in box fractions. null when the vertices span no volume (the box then stands in).
 */
export function meshShape(vertices, box) {
  if (!vertices || vertices.length < 12) return null;
  for (let k = 0; k < 3; k++) {
    let lo = Infinity,
      hi = -Infinity;
    for (let i = k; i < vertices.length; i += 3) ((lo = Math.min(lo, vertices[i])), (hi = Math.max(hi, vertices[i])));
    if (hi - lo < FLAT_M) return null;
  }
  const hull = hullOf(vertices);
  if (!hull || hull.faces.length < 4) return null;
  const corners = boxCorners(box);
  const seeds = Array.from({ length: 8 }, (_, c) => corners.slice(3 * c, 3 * c + 3));
  const samples = farthestPoints(seeds, surfaceCandidates(hull.faces), MESH_SAMPLE_POINTS);
  return { samples: Float64Array.from(samples.flat()), hull: fractionPlanes(hull.faces, box) };
}

// Props: rigid objects in the scene (a carried box, a chair, a wall; issue 18). A format reader
// (core/formats/prop-file.js) turns bytes into a plain Prop; the solver bridge samples it into
// points that join the interaction mesh (solver-input.js), the export fits its pose back.
//
// Prop = {
//   name, source: { file, format: 'glb' | 'gltf' | 'bvh' },
//   kind: 'moving' | 'fixed',  // moving: solved as a rigid body; fixed: environment, never moves
//   scaleWith: number | null,  // a moving prop grows with this character's scale (null: keeps its size)
//   box: { min: [x, y, z], max: [x, y, z] },   // its bounding box in its own frame, metres
//   frameTime, frameCount,     // its motion (1 frame: placed, static)
//   pose: Float64Array(frameCount * 12),       // per frame R (row-major 3x3) then t: world = R p + t
//   samples?: Float64Array(n * 3),   // a mesh prop's sample points (prop-shape.js): the box's 8 corners,
//                                    // then points of its hull's surface; absent: the box's 26 (propLocalPoints)
//   hull?: Float64Array(planes * 4), // its convex hull, a . s <= b in box fractions; absent: the box itself
// }

/** Sample points of a box: the 3 x 3 x 3 lattice of its corners, edge midpoints and face centres
 * (26 points; the solver's Prop, wasm/src/solver/types.h, wants the 8 corners first, corner k at
 * +x if bit 0, +y if bit 1, +z if bit 2). Local coordinates, Float64Array(26 * 3). */
export function propLocalPoints(box) {
  const at = (k, i) => (i === 0 ? box.min[k] : i === 2 ? box.max[k] : 0.5 * (box.min[k] + box.max[k]));
  const out = [];
  for (let c = 0; c < 8; c++) out.push(at(0, c & 1 ? 2 : 0), at(1, c & 2 ? 2 : 0), at(2, c & 4 ? 2 : 0));
  for (let z = 0; z < 3; z++)
    for (let y = 0; y < 3; y++)
      for (let x = 0; x < 3; x++) {
        const corner = x !== 1 && y !== 1 && z !== 1;
        if (corner || (x === 1 && y === 1 && z === 1)) continue;
        out.push(at(0, x), at(1, y), at(2, z));
      }
  return Float64Array.from(out);
}

export const PROP_POINTS = 26; // a box's lattice

/** The prop's sample points in its own frame: its mesh's (prop.samples) or its box's lattice. */
export function propPoints(prop) {
  return prop.samples ?? propLocalPoints(prop.box);
}

/** The prop's pose at scene frame t (fractional: blended; a static prop has one pose). */
export function propPoseAt(prop, t) {
  const last = prop.frameCount - 1;
  const f0 = Math.min(last, Math.max(0, Math.floor(t))),
    f1 = Math.min(last, f0 + 1),
    w = Math.min(1, Math.max(0, t - f0));
  const out = new Float64Array(12);
  for (let k = 0; k < 12; k++) out[k] = prop.pose[f0 * 12 + k] * (1 - w) + prop.pose[f1 * 12 + k] * w;
  return w > 1e-9 ? orthonormalPose(out) : out;
}

/** World points of a pose: R p + t for each local point. */
export function transformPoints(pose, local, out = new Float64Array(local.length)) {
  for (let i = 0; i < local.length; i += 3) {
    const x = local[i],
      y = local[i + 1],
      z = local[i + 2];
    for (let r = 0; r < 3; r++) out[i + r] = pose[3 * r] * x + pose[3 * r + 1] * y + pose[3 * r + 2] * z + pose[9 + r];
  }
  return out;
}

// Gram-Schmidt on the rotation's columns (a blend of two rotations is not one)
function orthonormalPose(p) {
  const col = (c) => [p[c], p[3 + c], p[6 + c]];
  const norm = (v) => {
    const n = Math.hypot(...v) || 1;
    return v.map((x) => x / n);
  };
  const x = norm(col(0));
  let y = col(1);
  const d = x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
  y = norm(y.map((v, k) => v - d * x[k]));
  const z = [x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]];
  for (let r = 0; r < 3; r++) {
    p[3 * r] = x[r];
    p[3 * r + 1] = y[r];
    p[3 * r + 2] = z[r];
  }
  return p;
}

/**
 * fitPropPose(prop, points) -> pose (12): the rigid pose that puts the box's local corners on the
 * solved world points (Float64Array of propPoints(prop).length, the corners first): its axes from
 * the mean of each direction's four box edges, made orthonormal, its translation from the points'
 * centroids.
 */
export function fitPropPose(prop, points) {
  const local = propPoints(prop);
  const P = local.length / 3;
  const axis = (k) => {
    const v = [0, 0, 0];
    for (let c = 0; c < 8; c++) {
      if (c & (1 << k)) continue;
      for (let r = 0; r < 3; r++) v[r] += points[3 * (c | (1 << k)) + r] - points[3 * c + r];
    }
    const len = prop.box.max[k] - prop.box.min[k];
    return v.map((x) => x / (4 * Math.max(len, 1e-9)));
  };
  const pose = new Float64Array(12);
  const [ax, ay, az] = [axis(0), axis(1), axis(2)];
  for (let r = 0; r < 3; r++) {
    pose[3 * r] = ax[r];
    pose[3 * r + 1] = ay[r];
    pose[3 * r + 2] = az[r];
  }
  orthonormalPose(pose);
  const cl = [0, 0, 0],
    cw = [0, 0, 0];
  for (let i = 0; i < P; i++)
    for (let r = 0; r < 3; r++) {
      cl[r] += local[3 * i + r] / P;
      cw[r] += points[3 * i + r] / P;
    }
  for (let r = 0; r < 3; r++)
    pose[9 + r] = cw[r] - (pose[3 * r] * cl[0] + pose[3 * r + 1] * cl[1] + pose[3 * r + 2] * cl[2]);
  return pose;
}

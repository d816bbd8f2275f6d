// 3x3 rotation matrices (row-major Float64Array(9)) for BVH Euler channels.
// BVH composes rotation channels in the order listed: for "Zrotation Yrotation Xrotation",
// R = Rz(z) * Ry(y) * Rx(x), acting on column vectors; angles in degrees.

const DEG = Math.PI / 180;

export function identity3(out = new Float64Array(9)) {
  out.fill(0);
  out[0] = out[4] = out[8] = 1;
  return out;
}

/** out = a * b (3x3, row-major); out may alias neither a nor b. */
export function mul3(a, b, out = new Float64Array(9)) {
  for (let r = 0; r < 3; r++) {
    for (let c = 0; c < 3; c++) {
      out[r * 3 + c] = a[r * 3] * b[c] + a[r * 3 + 1] * b[3 + c] + a[r * 3 + 2] * b[6 + c];
    }
  }
  return out;
}

/** Rotation about one axis ('X' | 'Y' | 'Z') by deg degrees. */
export function axisRotation(axis, deg, out = new Float64Array(9)) {
  const a = deg * DEG,
    c = Math.cos(a),
    s = Math.sin(a);
  identity3(out);
  if (axis === 'X') {
    out[4] = c;
    out[5] = -s;
    out[7] = s;
    out[8] = c;
  } else if (axis === 'Y') {
    out[0] = c;
    out[2] = s;
    out[6] = -s;
    out[8] = c;
  } else {
    out[0] = c;
    out[1] = -s;
    out[3] = s;
    out[4] = c;
  }
  return out;
}

/** Rotation by `angle` radians about the unit axis n (Rodrigues' formula), row-major. */
export function axisAngleMatrix([x, y, z], angle) {
  const c = Math.cos(angle),
    s = Math.sin(angle),
    t = 1 - c;
  return Float64Array.of(
    t * x * x + c,
    t * x * y - s * z,
    t * x * z + s * y,
    t * x * y + s * z,
    t * y * y + c,
    t * y * z - s * x,
    t * x * z - s * y,
    t * y * z + s * x,
    t * z * z + c,
  );
}

/**
 * Euler angles (degrees) for rotation matrix m in the given axis order (e.g. 'ZYX' meaning
 * R = Rz * Ry * Rx). Inverse of composing axisRotation in that order; any of the six
 * Tait-Bryan orders.
 */
export function matrixToEuler(m, order) {
  // Map the order onto the canonical R = R_i R_j R_k decomposition.
  const idx = { X: 0, Y: 1, Z: 2 };
  const i = idx[order[0]],
    j = idx[order[1]],
    k = idx[order[2]];
  // parity: +1 if (i,j,k) is an even permutation of (0,1,2)
  const even = j === (i + 1) % 3 ? 1 : -1;
  const M = (r, c) => m[r * 3 + c];
  // For R = R_i(a) R_j(b) R_k(c): R[i][k] = even * sin(b)
  const sb = Math.max(-1, Math.min(1, even * M(i, k)));
  const b = Math.asin(sb);
  let a, c;
  if (Math.abs(sb) < 1 - 1e-12) {
    a = Math.atan2(-even * M(j, k), M(k, k));
    c = Math.atan2(-even * M(i, j), M(i, i));
  } else {
    // gimbal lock: put everything in a
    c = 0;
    a = Math.atan2(even * M(k, j), M(j, j));
  }
  return [a / DEG, b / DEG, c / DEG];
}

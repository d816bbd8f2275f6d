// Small vector / rotation helpers for the demo-scene generator.
// Vectors are [x, y, z]; rotations are row-major 3x3 arrays (column vectors), the same
// convention as ../scene/rotation.js. Angles in degrees unless a name says otherwise.

import { axisAngleMatrix } from '../scene/rotation.js';

export const DEG = Math.PI / 180;

export const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
export const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
export const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
/** a + b * s */
export const madd = (a, b, s) => [a[0] + b[0] * s, a[1] + b[1] * s, a[2] + b[2] * s];
export const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
export const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
export const length = (a) => Math.hypot(a[0], a[1], a[2]);
export const dist = (a, b) => length(sub(a, b));
export const lerp = (a, b, t) => [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t];
export function normalize(a) {
  const l = length(a);
  if (!(l > 1e-12)) throw new Error('cannot normalize a zero vector');
  return [a[0] / l, a[1] / l, a[2] / l];
}
/** Component of v perpendicular to the unit vector n, normalized. */
export const perpTo = (v, n) => normalize(madd(v, n, -dot(v, n)));

export const clamp = (x, lo, hi) => Math.min(hi, Math.max(lo, x));
/** 0 -> 0, 1 -> 1 with zero slope at both ends; clamped outside. */
export function smoothstep(t) {
  t = clamp(t, 0, 1);
  return t * t * (3 - 2 * t);
}
export function smootherstep(t) {
  t = clamp(t, 0, 1);
  return t * t * t * (t * (6 * t - 15) + 10);
}

export const IDENTITY = Object.freeze([1, 0, 0, 0, 1, 0, 0, 0, 1]);

/** Rotation whose columns are the given (orthonormal) axes. */
export const fromAxes = (x, y, z) => [x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]];
export const column = (m, c) => [m[c], m[3 + c], m[6 + c]];

export function mulMM(a, b) {
  const o = new Array(9);
  for (let r = 0; r < 3; r++) {
    for (let c = 0; c < 3; c++) o[r * 3 + c] = a[r * 3] * b[c] + a[r * 3 + 1] * b[3 + c] + a[r * 3 + 2] * b[6 + c];
  }
  return o;
}
export const mulMV = (m, v) => [
  m[0] * v[0] + m[1] * v[1] + m[2] * v[2],
  m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
  m[6] * v[0] + m[7] * v[1] + m[8] * v[2],
];
export const transpose = (m) => [m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]];

export function rotX(deg) {
  const c = Math.cos(deg * DEG),
    s = Math.sin(deg * DEG);
  return [1, 0, 0, 0, c, -s, 0, s, c];
}
export function rotY(deg) {
  const c = Math.cos(deg * DEG),
    s = Math.sin(deg * DEG);
  return [c, 0, s, 0, 1, 0, -s, 0, c];
}
export function rotZ(deg) {
  const c = Math.cos(deg * DEG),
    s = Math.sin(deg * DEG);
  return [c, -s, 0, s, c, 0, 0, 0, 1];
}
/** Rz(z) * Ry(y) * Rx(x): the BVH "Zrotation Yrotation Xrotation" order. */
export const eulerZYXToMatrix = (z, y, x) => mulMM(rotZ(z), mulMM(rotY(y), rotX(x)));

/** Rotation of angle deg about the unit axis (Rodrigues). */
export function axisAngle(axis, deg) {
  return Array.from(axisAngleMatrix(normalize(axis), deg * DEG));
}

const wrapNear = (a, ref) => a + 360 * Math.round((ref - a) / 360);

/**
 * [z, y, x] degrees with Rz * Ry * Rx = m. Of the two Euler solutions (and their 360-degree
 * aliases) the one nearest prev is returned, so channel curves stay continuous over time.
 */
export function matrixToEulerZYX(m, prev = null) {
  const sy = clamp(-m[6], -1, 1);
  let y = Math.asin(sy) / DEG;
  let z, x;
  if (Math.abs(sy) < 1 - 1e-9) {
    z = Math.atan2(m[3], m[0]) / DEG;
    x = Math.atan2(m[7], m[8]) / DEG;
  } else {
    // Gimbal lock: only z - x (y = +90) or z + x (y = -90) is defined; keep z from prev.
    z = prev ? prev[0] : 0;
    const zx = Math.atan2(-m[1], m[4]) / DEG; // equals z - x*sign(y)
    x = sy > 0 ? z - zx : zx - z;
  }
  if (!prev) return [z, y, x];
  const a = [wrapNear(z, prev[0]), wrapNear(y, prev[1]), wrapNear(x, prev[2])];
  const b = [wrapNear(z + 180, prev[0]), wrapNear(180 - y, prev[1]), wrapNear(x + 180, prev[2])];
  const d = (e) => Math.abs(e[0] - prev[0]) + Math.abs(e[1] - prev[1]) + Math.abs(e[2] - prev[2]);
  return d(b) < d(a) ? b : a;
}

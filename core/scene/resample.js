// Resampling a Character's motion to another frame rate, so characters from files with
// different rates share one timeline (makeScene). Rotations are interpolated as rotations
// (quaternion slerp of each joint's local rotation), positions linearly; the result keeps the
// file's channels and orders, with Euler angles kept continuous from frame to frame.

import { matrixToEuler } from './rotation.js';

const DEG = Math.PI / 180;

/** Quaternion [w, x, y, z] of R = R_a1 R_a2 R_a3 (axes in channel order, degrees). */
function eulerToQuat(axes, angles, out) {
  let w = 1,
    x = 0,
    y = 0,
    z = 0;
  for (let k = 0; k < axes.length; k++) {
    const h = (angles[k] * DEG) / 2,
      c = Math.cos(h),
      s = Math.sin(h);
    const bx = axes[k] === 0 ? s : 0,
      by = axes[k] === 1 ? s : 0,
      bz = axes[k] === 2 ? s : 0;
    const nw = w * c - x * bx - y * by - z * bz;
    const nx = w * bx + x * c + y * bz - z * by;
    const ny = w * by - x * bz + y * c + z * bx;
    const nz = w * bz + x * by - y * bx + z * c;
    w = nw;
    x = nx;
    y = ny;
    z = nz;
  }
  out[0] = w;
  out[1] = x;
  out[2] = y;
  out[3] = z;
  return out;
}

function slerp(a, b, t, out) {
  let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const s = d < 0 ? -1 : 1; // the shorter way round
  d *= s;
  let wa = 1 - t,
    wb = t * s;
  if (d < 0.9999) {
    const th = Math.acos(d),
      sn = Math.sin(th);
    wa = Math.sin((1 - t) * th) / sn;
    wb = (Math.sin(t * th) / sn) * s;
  }
  for (let k = 0; k < 4; k++) out[k] = wa * a[k] + wb * b[k];
  const n = Math.hypot(out[0], out[1], out[2], out[3]) || 1;
  for (let k = 0; k < 4; k++) out[k] /= n;
  return out;
}

function quatToMatrix(q, m) {
  const [w, x, y, z] = q;
  m[0] = 1 - 2 * (y * y + z * z);
  m[1] = 2 * (x * y - w * z);
  m[2] = 2 * (x * z + w * y);
  m[3] = 2 * (x * y + w * z);
  m[4] = 1 - 2 * (x * x + z * z);
  m[5] = 2 * (y * z - w * x);
  m[6] = 2 * (x * z - w * y);
  m[7] = 2 * (y * z + w * x);
  m[8] = 1 - 2 * (x * x + y * y);
  return m;
}

/** Of the two Euler solutions of one rotation, the one closest to ref, each angle wrapped near it. */
function closestEuler(e, ref) {
  const wrap = (v, r) => v + 360 * Math.round((r - v) / 360);
  const a = [wrap(e[0], ref[0]), wrap(e[1], ref[1]), wrap(e[2], ref[2])];
  const b = [wrap(e[0] + 180, ref[0]), wrap(180 - e[1], ref[1]), wrap(e[2] + 180, ref[2])];
  const d = (v) => Math.abs(v[0] - ref[0]) + Math.abs(v[1] - ref[1]) + Math.abs(v[2] - ref[2]);
  return d(b) < d(a) - 1e-9 ? b : a;
}

/** Frames at `fps` covering the same time as the character's own frames. */
export function resampledFrameCount(character, fps) {
  return Math.floor((character.frameCount - 1) * character.frameTime * fps + 1e-6) + 1;
}

/**
 * resampleCharacter(character, fps) -> a new Character on frames 1/fps apart, starting with
 * the same first frame; `resampledFrom` holds the file's own rate. Joints with three rotation
 * channels are slerped; other channels (positions, single or paired rotations) interpolated
 * linearly. The rest frame, joints and channels are the original's.
 */
export function resampleCharacter(character, fps) {
  const { channelCount: C, motion, joints, frameCount: F } = character;
  const ratio = 1 / (character.frameTime * fps); // source frames per target frame
  const N = resampledFrameCount(character, fps);
  const out = new Float64Array(N * C);
  const groups = joints
    .filter((j) => !j.isEndSite)
    .map((j) => {
      const rot = [];
      j.channels.forEach((c, k) => {
        if (c.endsWith('rotation')) rot.push(k);
      });
      const slerped = rot.length === 3 ? rot.map((k) => j.channelOffset + k) : [];
      const order = slerped.length ? rot.map((k) => j.channels[k][0]).join('') : '';
      return { slerped, order, axes: rot.map((k) => 'XYZ'.indexOf(j.channels[k][0])) };
    });
  const isSlerped = new Uint8Array(C);
  for (const g of groups) for (const c of g.slerped) isSlerped[c] = 1;
  const qa = new Float64Array(4),
    qb = new Float64Array(4),
    q = new Float64Array(4),
    m = new Float64Array(9);
  const ea = [0, 0, 0],
    eb = [0, 0, 0];
  for (let i = 0; i < N; i++) {
    const t = Math.min(i * ratio, F - 1);
    const f0 = Math.floor(t),
      f1 = Math.min(f0 + 1, F - 1),
      w = t - f0;
    const a = f0 * C,
      b = f1 * C,
      o = i * C;
    for (let c = 0; c < C; c++) if (!isSlerped[c]) out[o + c] = motion[a + c] * (1 - w) + motion[b + c] * w;
    for (const g of groups) {
      if (!g.slerped.length) continue;
      for (let k = 0; k < 3; k++) {
        ea[k] = motion[a + g.slerped[k]];
        eb[k] = motion[b + g.slerped[k]];
      }
      slerp(eulerToQuat(g.axes, ea, qa), eulerToQuat(g.axes, eb, qb), w, q);
      // the linear blend of the neighbours' angles picks which equivalent angles to write
      const ref = [0, 1, 2].map((k) => ea[k] * (1 - w) + eb[k] * w);
      const e = closestEuler(matrixToEuler(quatToMatrix(q, m), g.order), ref);
      for (let k = 0; k < 3; k++) out[o + g.slerped[k]] = e[k];
    }
  }
  return { ...character, frameTime: 1 / fps, frameCount: N, motion: out, resampledFrom: 1 / character.frameTime };
}

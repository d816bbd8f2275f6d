// FBX reader: binary and ASCII FBX -> scene Characters (see ../scene/README.md), one per
// skeleton, with BVH-like channels. three's FBXLoader does the parsing; this module picks the
// skeletons out of its scene graph and samples the chosen take at the file's frame rate.
// Pure: runs in Node and in the browser alike (no DOM, no I/O, no globals touched).
//
// What the Character holds:
// - joints: every Bone (FBX LimbNode/Root, or a skin cluster's link) of one skeleton, depth
//   first in file order. A leaf joint whose name marks it as an end marker (Blender's
//   '<bone>_end' leaf bones, '..._End', '...Nub') and whose translation never changes becomes
//   an End Site named '<parent>_End'. Meshes, cameras, lights and other nodes are ignored.
// - rest: the pose the loader builds the bones in (BindPose where the file has one, else the
//   nodes' Lcl transforms). Offsets are rest-pose vectors from parent to joint in world axes,
//   so all-zero channels give that rest pose with BVH's axis-aligned joint frames.
// - channels: root 'Xposition Yposition Zposition Zrotation Yrotation Xrotation'; other joints
//   'Zrotation Yrotation Xrotation', with 'Xposition Yposition Zposition' in front where the
//   joint's translation from its parent is animated. Rotations in degrees, R = Rz Ry Rx: the
//   rotation of the joint's frame relative to its rest orientation.
// - units: positions stay in the file's unit with unitMeters = UnitScaleFactor / 100 (FBX's
//   UnitScaleFactor is centimetres per unit; 1 when absent), so a Blender FBX written with
//   'FBX units scale' gives metres (unitMeters 1) and a 3ds Max / Maya one centimetres (0.01).
// - axes: the world is turned into Y up, +Z front, +X right from GlobalSettings UpAxis /
//   FrontAxis / CoordAxis (and signs); files whose axes are left-handed are mirrored.
// Loading the bytes with three's FBXLoader (the patches it needs): fbx-loader.js.

import { PropertyBinding } from 'three';
import { FormatError } from './errors.js';
import { fileFrameRate, readFBXHeader } from './fbx-header.js';
import { loadWithThree, toU8 } from './fbx-loader.js';
import { matrixToEuler } from '../scene/rotation.js';
import { checkSampling } from './limits.js';
import { takeSpan } from './fbx-take.js';

const END_MARKER = /(?:[_\s.:-](?:end|nub|site|tip)|[a-z0-9](?:End|Nub|Site|Tip))$/i;

/** listFBXTakes(bytes, { file }) -> take (animation stack) names in file order. */
export function listFBXTakes(bytes, { file = '' } = {}) {
  return readFBXHeader(toU8(bytes), file).stacks.map((s) => s.name);
}

// ---------------------------------------------------------------- small 3x3 algebra (row-major)

/** Rotation part of a three.js Matrix4 (column-major elements), scale divided out. */
function rotationOf(m, out) {
  const e = m.elements;
  for (let c = 0; c < 3; c++) {
    const len = Math.hypot(e[4 * c], e[4 * c + 1], e[4 * c + 2]) || 1;
    for (let r = 0; r < 3; r++) out[3 * r + c] = e[4 * c + r] / len;
  }
  return out;
}

function mul(a, b, out = new Float64Array(9)) {
  for (let r = 0; r < 3; r++) {
    for (let c = 0; c < 3; c++) out[3 * r + c] = a[3 * r] * b[c] + a[3 * r + 1] * b[3 + c] + a[3 * r + 2] * b[6 + c];
  }
  return out;
}

function mulT(a, b, out = new Float64Array(9)) {
  // a * b^T
  for (let r = 0; r < 3; r++) {
    for (let c = 0; c < 3; c++)
      out[3 * r + c] = a[3 * r] * b[3 * c] + a[3 * r + 1] * b[3 * c + 1] + a[3 * r + 2] * b[3 * c + 2];
  }
  return out;
}

function tMul(a, b, out = new Float64Array(9)) {
  // a^T * b
  for (let r = 0; r < 3; r++) {
    for (let c = 0; c < 3; c++) out[3 * r + c] = a[r] * b[c] + a[3 + r] * b[3 + c] + a[6 + r] * b[6 + c];
  }
  return out;
}

function apply(a, v, out, o = 0) {
  const x = v[0],
    y = v[1],
    z = v[2];
  out[o] = a[0] * x + a[1] * y + a[2] * z;
  out[o + 1] = a[3] * x + a[4] * y + a[5] * z;
  out[o + 2] = a[6] * x + a[7] * y + a[8] * z;
  return out;
}

/**
 * The turn from the file's axes to Y up, +Z front, +X right: rows are the file's coord, up
 * and front axes. GlobalSettings defaults (absent values) are FBX's: Y up, +Z front, +X.
 */
export function axisMatrix(globals) {
  const axis = (index, sign) => {
    const v = [0, 0, 0];
    v[index] = sign < 0 ? -1 : 1;
    return v;
  };
  const num = (k, d) => (Number.isInteger(globals[k]) ? globals[k] : d);
  const up = axis(num('UpAxis', 1), num('UpAxisSign', 1));
  const front = axis(num('FrontAxis', 2), num('FrontAxisSign', 1));
  const coord = axis(num('CoordAxis', 0), num('CoordAxisSign', 1));
  const used = new Set([up, front, coord].map((v) => v.findIndex((x) => x !== 0)));
  if (used.size !== 3) return new Float64Array([1, 0, 0, 0, 1, 0, 0, 0, 1]);
  return new Float64Array([...coord, ...up, ...front]);
}

// ---------------------------------------------------------------- skeletons

/** Skeletons in the loaded scene: groups of Bone trees that share a non-bone parent. */
function findSkeletons(root) {
  const groups = [];
  const byOwner = new Map();
  root.traverse((o) => {
    if (!o.isBone || (o.parent && o.parent.isBone)) return;
    // root bones directly under the loader's own top group are separate skeletons
    const owner = o.parent && !(o.parent === root && root.ID === undefined) ? o.parent : o;
    let g = byOwner.get(owner);
    if (!g) {
      g = { owner: owner === o ? null : owner, roots: [] };
      byOwner.set(owner, g);
      groups.push(g);
    }
    g.roots.push(o);
  });
  return groups;
}

function originalName(obj, names) {
  return names.get(obj.ID) ?? obj.userData.originalName ?? obj.name;
}

function uniqueName(name, used) {
  let n = name || 'character',
    k = 2;
  while (used.has(n)) n = `${name || 'character'} ${k++}`;
  used.add(n);
  return n;
}

// ---------------------------------------------------------------- sampling

/** The clip's position / quaternion / scale tracks bound to their nodes (also ../formats/prop-fbx.js). */
export function bindTracks(root, clip) {
  const bound = [];
  for (const track of clip.tracks) {
    let parsed;
    try {
      parsed = PropertyBinding.parseTrackName(track.name);
    } catch {
      continue;
    }
    const prop = parsed.propertyName;
    if (prop !== 'position' && prop !== 'quaternion' && prop !== 'scale') continue;
    const node = root.name === parsed.nodeName ? root : root.getObjectByName(parsed.nodeName);
    if (!node) continue;
    bound.push({ node, prop, interpolant: track.createInterpolant() });
  }
  return bound;
}

/** Closest equivalent of Z-Y-X Euler angles e to the previous frame's p (degrees). */
function continuous(e, p) {
  const wrap = (v, ref) => v + 360 * Math.round((ref - v) / 360);
  const a = [wrap(e[0], p[0]), wrap(e[1], p[1]), wrap(e[2], p[2])];
  const b = [wrap(e[0] + 180, p[0]), wrap(180 - e[1], p[1]), wrap(e[2] + 180, p[2])];
  const d = (x) => Math.abs(x[0] - p[0]) + Math.abs(x[1] - p[1]) + Math.abs(x[2] - p[2]);
  return d(b) < d(a) - 1e-9 ? b : a;
}

/**
 * parseFBX(bytes, { file, take, fps }) -> { characters, takes, take, fps }.
 * take: index or name of the animation stack (default the first); fps: sampling rate
 * (default the file's frame rate). Throws FormatError for files that are not FBX, hold no
 * skeleton or no animation, or name a take that is not there.
 */
export function parseFBX(bytes, options = {}) {
  const file = options.file ?? '';
  const u8 = toU8(bytes);
  const header = readFBXHeader(u8, file);
  const root = loadWithThree(u8, header, file);
  const names = new Map(header.models.map((m) => [m.id, m.name]));

  const skeletons = findSkeletons(root);
  if (!skeletons.length) {
    throw new FormatError('the FBX has no skeleton (no bones / LimbNodes; only meshes or other nodes)', { file });
  }
  const takes = header.stacks.map((s) => s.name);
  const clips = root.animations ?? [];
  if (!takes.length || !clips.length) {
    throw new FormatError('the FBX has no animation (no animation stacks / takes with keys)', { file });
  }
  let takeIndex = 0;
  if (options.take !== undefined && options.take !== null) {
    takeIndex = typeof options.take === 'number' ? options.take : takes.indexOf(String(options.take));
    if (!(takeIndex >= 0 && takeIndex < takes.length)) {
      const names = takes.map((t) => JSON.stringify(t)).join(', ');
      throw new FormatError(`the FBX has no take ${JSON.stringify(options.take)} (takes: ${names})`, { file });
    }
  }
  const stack = header.stacks[takeIndex];
  const clip = clips.find((c) => c.name === stack.name) ?? clips[takeIndex];
  if (!clip) throw new FormatError(`the take ${JSON.stringify(stack.name)} has no animation`, { file });

  const fileFps = fileFrameRate(header.globals);
  const fps = options.fps > 0 ? options.fps : fileFps;
  const { start, stop } = takeSpan(stack, clip);
  const frameCount = Math.max(1, Math.floor((stop - start) * fps + 1e-6) + 1);
  let boneCount = 0;
  root.traverse((o) => {
    if (o.isBone) boneCount++;
  });
  checkSampling({ fps, frameCount, bones: boneCount }, file, options); // before the sampling buffers exist

  // rest pose, as loaded
  const rest = [];
  root.traverse((o) => rest.push([o, o.position.clone(), o.quaternion.clone(), o.scale.clone()]));
  root.updateMatrixWorld(true);
  const A = axisMatrix(header.globals);
  const unitMeters = (header.globals.UnitScaleFactor > 0 ? header.globals.UnitScaleFactor : 1) / 100;

  // joints of every skeleton, depth first
  const chars = skeletons.map((g) => {
    const bones = [];
    const parentOf = [];
    const visit = (b, parent) => {
      const i = bones.length;
      bones.push(b);
      parentOf.push(parent);
      for (const c of b.children) if (c.isBone) visit(c, i);
    };
    for (const r of g.roots) visit(r, -1);
    const restR = bones.map((b) => rotationOf(b.matrixWorld, new Float64Array(9)));
    const restP = bones.map((b) => {
      const e = b.matrixWorld.elements;
      return apply(A, [e[12], e[13], e[14]], new Float64Array(3));
    });
    return {
      group: g,
      bones,
      parentOf,
      restR,
      restP,
      P: new Float64Array(frameCount * 3 * bones.length),
      R: new Float64Array(frameCount * 9 * bones.length),
    };
  });

  // sample the take
  const bound = bindTracks(root, clip);
  const Rm = new Float64Array(9),
    D = new Float64Array(9),
    T = new Float64Array(9);
  for (let f = 0; f < frameCount; f++) {
    const t = start + f / fps;
    for (const { node, prop, interpolant } of bound) node[prop].fromArray(interpolant.evaluate(t));
    root.updateMatrixWorld(true);
    for (const c of chars) {
      const J = c.bones.length;
      c.bones.forEach((b, j) => {
        const e = b.matrixWorld.elements;
        apply(A, [e[12], e[13], e[14]], c.P, (f * J + j) * 3);
        mulT(rotationOf(b.matrixWorld, Rm), c.restR[j], D); // world turn since rest, file axes
        mul(A, D, T);
        mulT(T, A, D); // ... in Y-up axes
        c.R.set(D, (f * J + j) * 9);
      });
    }
  }
  for (const [o, p, q, s] of rest) {
    o.position.copy(p);
    o.quaternion.copy(q);
    o.scale.copy(s);
  }
  root.updateMatrixWorld(true);

  const usedNames = new Set();
  const characters = chars.map((c) =>
    buildCharacter(c, {
      file,
      fps,
      frameCount,
      unitMeters,
      name: uniqueName(c.group.owner ? originalName(c.group.owner, names) : originalName(c.bones[0], names), usedNames),
      names,
    }),
  );
  return { characters, takes, take: stack.name, fps };
}

function buildCharacter(c, { file, fps, frameCount, unitMeters, name, names }) {
  const { bones, parentOf, restP, P, R } = c;
  const J = bones.length;
  const hasChildren = parentOf.map(() => false);
  parentOf.forEach((p) => {
    if (p >= 0) hasChildren[p] = true;
  });

  // rest offsets (world axes) and whether each joint's translation from its parent moves
  let lo = [Infinity, Infinity, Infinity],
    hi = [-Infinity, -Infinity, -Infinity];
  for (const p of restP)
    for (let a = 0; a < 3; a++) {
      lo[a] = Math.min(lo[a], p[a]);
      hi[a] = Math.max(hi[a], p[a]);
    }
  const extent = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
  const tol = 1e-4 * extent;
  const offsets = bones.map((_, j) => {
    const p = parentOf[j];
    return p < 0 ? Array.from(restP[j]) : [0, 1, 2].map((a) => restP[j][a] - restP[p][a]);
  });
  const local = new Float64Array(frameCount * 3 * J); // translation in the parent's frame
  const moves = bones.map(() => false);
  const d = new Float64Array(3);
  for (let f = 0; f < frameCount; f++) {
    for (let j = 0; j < J; j++) {
      const p = parentOf[j];
      if (p < 0) continue;
      for (let a = 0; a < 3; a++) d[a] = P[(f * J + j) * 3 + a] - P[(f * J + p) * 3 + a];
      const Rp = R.subarray((f * J + p) * 9, (f * J + p) * 9 + 9);
      const o = (f * J + j) * 3;
      for (let a = 0; a < 3; a++) local[o + a] = Rp[a] * d[0] + Rp[3 + a] * d[1] + Rp[6 + a] * d[2];
      if (Math.hypot(local[o] - offsets[j][0], local[o + 1] - offsets[j][1], local[o + 2] - offsets[j][2]) > tol)
        moves[j] = true;
    }
  }

  const joints = [];
  let channelCount = 0;
  const jointName = (j) => originalName(bones[j], names);
  for (let j = 0; j < J; j++) {
    const p = parentOf[j];
    const isEndSite = p >= 0 && !hasChildren[j] && !moves[j] && END_MARKER.test(jointName(j));
    let channels;
    if (isEndSite) channels = [];
    else if (p < 0 || moves[j])
      channels = ['Xposition', 'Yposition', 'Zposition', 'Zrotation', 'Yrotation', 'Xrotation'];
    else channels = ['Zrotation', 'Yrotation', 'Xrotation'];
    joints.push({
      name: isEndSite ? `${jointName(p)}_End` : jointName(j),
      parent: p,
      offset: offsets[j],
      channels,
      channelOffset: channelCount,
      isEndSite,
    });
    channelCount += channels.length;
  }

  const motion = new Float64Array(frameCount * channelCount);
  const prev = joints.map(() => [0, 0, 0]);
  const rel = new Float64Array(9);
  for (let f = 0; f < frameCount; f++) {
    const row = f * channelCount;
    for (let j = 0; j < J; j++) {
      const joint = joints[j];
      if (joint.isEndSite) continue;
      let k = row + joint.channelOffset;
      const p = joint.parent;
      if (joint.channels.length === 6) {
        for (let a = 0; a < 3; a++) {
          const v = p < 0 ? P[(f * J + j) * 3 + a] : local[(f * J + j) * 3 + a];
          motion[k++] = v - joint.offset[a];
        }
      }
      const Rj = R.subarray((f * J + j) * 9, (f * J + j) * 9 + 9);
      if (p < 0) rel.set(Rj);
      else tMul(R.subarray((f * J + p) * 9, (f * J + p) * 9 + 9), Rj, rel);
      const e = continuous(matrixToEuler(rel, 'ZYX'), prev[j]);
      prev[j] = e;
      motion[k] = e[0];
      motion[k + 1] = e[1];
      motion[k + 2] = e[2];
    }
  }

  return {
    name,
    source: { file, format: 'fbx' },
    unitMeters,
    frameTime: 1 / fps,
    frameCount,
    channelCount,
    joints,
    motion,
    restFrame: null,
  };
}

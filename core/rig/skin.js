// A loaded three.js scene (from GLTFLoader or FBXLoader) -> Rig joints and Mesh (README.md).
// The loaders did the parsing; this picks the skeleton out of the scene graph, bakes the file's
// axes and units and every non-joint ancestor into world transforms, and skins each vertex
// into the rest pose with the same sum three's SkinnedMesh uses, so the Rig is what three draws.

import { BufferAttribute, BufferGeometry, Matrix4, Quaternion, Vector3 } from 'three';
import { mergeVertices } from 'three/addons/utils/BufferGeometryUtils.js';
import { NO_SKELETON, RIG_LIMITS, rigError, tooManyVertices } from './limits.js';

// a triangle mesh has about six corners per vertex: more than this many corners per allowed
// vertex is over the limit before the corners are merged
const CORNERS_PER_VERTEX = 8;

/** The 4x4 that takes file world coordinates to metres, Y up: unitMeters * axis (row-major 3x3). */
export function worldConversion(axis, unitMeters) {
  const a = axis,
    s = unitMeters;
  return new Matrix4().set(
    s * a[0],
    s * a[1],
    s * a[2],
    0,
    s * a[3],
    s * a[4],
    s * a[5],
    0,
    s * a[6],
    s * a[7],
    s * a[8],
    0,
    0,
    0,
    0,
    1,
  );
}

/** Depth-first joints (parents first) and the nearest joint ancestor of each. */
function collectJoints(root, isJoint) {
  const objects = [];
  const index = new Map();
  root.traverse((o) => {
    if (isJoint(o)) {
      index.set(o, objects.length);
      objects.push(o);
    }
  });
  const parent = objects.map((o) => {
    for (let a = o.parent; a; a = a.parent) if (index.has(a)) return index.get(a);
    return -1;
  });
  return { objects, index, parent };
}

/** Top joint of each joint's tree. */
function treeRoots(parent) {
  const top = parent.map((_, j) => j);
  for (let j = 0; j < parent.length; j++) if (parent[j] >= 0) top[j] = top[parent[j]]; // parents come first
  return top;
}

/**
 * The skeleton: the joint trees the skinned meshes use (all of them), else the largest tree.
 * Returns the kept joint objects, parents, and the meshes whose bones are all kept.
 */
function pickSkeleton(all, meshes, warnings) {
  const top = treeRoots(all.parent);
  const used = new Set();
  for (const m of meshes) for (const b of m.skeleton.bones) if (all.index.has(b)) used.add(top[all.index.get(b)]);
  if (!used.size) {
    const size = new Map();
    for (const t of top) size.set(t, (size.get(t) ?? 0) + 1);
    let best = -1;
    for (const [t, n] of size) if (best < 0 || n > size.get(best)) best = t;
    used.add(best);
  }
  const keep = all.objects.map((_, j) => used.has(top[j]));
  const dropped = keep.filter((k) => !k).length;
  if (dropped) warnings.push(`${dropped} joints of other skeletons that no mesh uses are left out`);
  const remap = new Map();
  const objects = [],
    parent = [];
  all.objects.forEach((o, j) => {
    if (!keep[j]) return;
    remap.set(j, objects.length);
    objects.push(o);
    parent.push(all.parent[j] < 0 ? -1 : remap.get(all.parent[j]));
  });
  const index = new Map(objects.map((o, j) => [o, j]));
  return { objects, parent, index, meshes: meshes.filter((m) => m.skeleton.bones.every((b) => index.has(b))) };
}

const r6 = (v) => Math.round(v * 1e9) / 1e9 || 0; // drops float noise below a nanometre, and -0

function restJoints(skeleton, C, nameOf) {
  const world = skeleton.objects.map((o) => {
    const p = new Vector3(),
      q = new Quaternion(),
      s = new Vector3();
    new Matrix4().multiplyMatrices(C, o.matrixWorld).decompose(p, q, s);
    return new Matrix4().compose(p, q, new Vector3(1, 1, 1));
  });
  return skeleton.objects.map((o, j) => {
    const p = new Vector3(),
      q = new Quaternion(),
      s = new Vector3();
    world[j].decompose(p, q, s);
    const lp = new Vector3(),
      lq = new Quaternion();
    const par = skeleton.parent[j];
    const local = par < 0 ? world[j].clone() : new Matrix4().copy(world[par]).invert().multiply(world[j]);
    local.decompose(lp, lq, s);
    return {
      name: nameOf(o),
      parent: par,
      isEndSite: false,
      restLocal: { position: lp.toArray().map(r6), quaternion: lq.toArray().map(r6), scale: o.scale.toArray().map(r6) },
      restWorld: { position: p.toArray().map(r6), quaternion: q.toArray().map(r6) },
    };
  });
}

/** How far the file's bind pose is from its rest pose: worst bone offset (metres) and turn (degrees). */
function bindDeviation(mesh, unitMeters) {
  let metres = 0,
    degrees = 0;
  const k = new Matrix4(),
    p = new Vector3(),
    q = new Quaternion(),
    s = new Vector3();
  mesh.skeleton.bones.forEach((b, i) => {
    k.multiplyMatrices(b.matrixWorld, mesh.skeleton.boneInverses[i]).decompose(p, q, s);
    metres = Math.max(metres, p.length() * unitMeters);
    degrees = Math.max(degrees, (2 * Math.acos(Math.min(1, Math.abs(q.w))) * 180) / Math.PI);
  });
  return { metres, degrees };
}

/** One mesh's vertices skinned into the rest pose, converted, appended to out. */
function appendMesh(mesh, skeleton, C, out, warnings) {
  const g = mesh.geometry;
  const pos = g.attributes.position,
    nrm = g.attributes.normal;
  const si = g.attributes.skinIndex,
    sw = g.attributes.skinWeight;
  const n = pos.count,
    base = out.count;
  // per bone: file world <- mesh local at the rest pose (three's skinning sum, then C)
  const K = mesh.skeleton.bones.map(
    (b, i) =>
      new Matrix4().multiplyMatrices(C, b.matrixWorld).multiply(mesh.skeleton.boneInverses[i]).multiply(mesh.bindMatrix)
        .elements,
  );
  const joint = mesh.skeleton.bones.map((b) => skeleton.index.get(b));
  const S = new Float64Array(16);
  let unweighted = 0;
  for (let v = 0; v < n; v++) {
    const ids = [si.getX(v), si.getY(v), si.getZ(v), si.getW(v)];
    const ws = [sw.getX(v), sw.getY(v), sw.getZ(v), sw.getW(v)];
    let total = ws.reduce((a, b) => a + b, 0);
    if (!(total > 0)) {
      unweighted++;
      ids.fill(0);
      ws.fill(0);
      ws[0] = 1;
      total = 1;
    }
    S.fill(0);
    for (let k = 0; k < 4; k++) {
      const w = ws[k] / total;
      out.skinIndex[4 * (base + v) + k] = w > 0 ? joint[ids[k]] : 0;
      out.skinWeight[4 * (base + v) + k] = w;
      if (w > 0) for (let e = 0; e < 16; e++) S[e] += w * K[ids[k]][e];
    }
    const x = pos.getX(v),
      y = pos.getY(v),
      z = pos.getZ(v),
      o = 3 * (base + v);
    for (let r = 0; r < 3; r++) out.positions[o + r] = S[r] * x + S[4 + r] * y + S[8 + r] * z + S[12 + r];
    if (nrm) {
      // exact for rotations and uniform scales, which is what skeletons hold
      const a = nrm.getX(v),
        b = nrm.getY(v),
        c = nrm.getZ(v);
      const t = [0, 1, 2].map((r) => S[r] * a + S[4 + r] * b + S[8 + r] * c);
      const len = Math.hypot(t[0], t[1], t[2]) || 1;
      for (let r = 0; r < 3; r++) out.normals[o + r] = t[r] / len;
    }
  }
  const name = mesh.name || 'a mesh';
  if (unweighted) warnings.push(`${unweighted} vertices of ${name} have no skin weights: joint 0 moves them`);
  const index = g.index ? g.index.array : null;
  const tris = index ? index.length : n;
  for (let t = 0; t < tris; t++) out.indices.push(base + (index ? index[t] : t));
  out.count += n;
}

/** Corners of non-indexed meshes (FBXLoader's) merged into shared vertices. */
function mergeCorners(out) {
  const g = new BufferGeometry();
  g.setAttribute('position', new BufferAttribute(out.positions, 3));
  if (out.normals) g.setAttribute('normal', new BufferAttribute(out.normals, 3));
  g.setAttribute('skinIndex', new BufferAttribute(new Float32Array(out.skinIndex), 4));
  g.setAttribute('skinWeight', new BufferAttribute(out.skinWeight, 4));
  g.setIndex(new BufferAttribute(Uint32Array.from(out.indices), 1));
  const m = mergeVertices(g);
  return {
    positions: Float32Array.from(m.attributes.position.array),
    normals: out.normals ? Float32Array.from(m.attributes.normal.array) : null,
    skinIndex: Uint16Array.from(m.attributes.skinIndex.array),
    skinWeight: Float32Array.from(m.attributes.skinWeight.array),
    indices: Uint32Array.from(m.index.array),
  };
}

/**
 * rigFromScene(root, options) -> { joints, mesh, warnings }.
 * options: file, isJoint(obj), nameOf(obj), axis (row-major 3x3 file axes -> Y up), unitMeters,
 * maxVertices, merge (weld the corners of non-indexed meshes), warnings (array to append to).
 */
export function rigFromScene(root, options) {
  const { file, isJoint, nameOf, axis, unitMeters, merge = false } = options;
  const maxVertices = options.maxVertices ?? RIG_LIMITS.maxVertices;
  const warnings = options.warnings ?? [];
  root.updateMatrixWorld(true);
  const all = collectJoints(root, isJoint);
  if (!all.objects.length) throw rigError('no-skeleton', NO_SKELETON, file);
  const skinned = [];
  let unskinned = 0;
  root.traverse((o) => {
    if (o.isSkinnedMesh && o.skeleton) skinned.push(o);
    else if (o.isMesh) unskinned++;
  });
  const skeleton = pickSkeleton(all, skinned, warnings);
  if (skeleton.objects.length > RIG_LIMITS.maxJoints) {
    const n = skeleton.objects.length;
    throw rigError('too-many-joints', `has ${n} joints; the limit is ${RIG_LIMITS.maxJoints}`, file);
  }
  const C = worldConversion(axis, unitMeters);
  const joints = restJoints(skeleton, C, nameOf);

  const meshes = skeleton.meshes;
  if (!meshes.length) {
    const unbound = 'the mesh is not skinned to the skeleton: it is left out (skeleton only)';
    warnings.push(unskinned || skinned.length ? unbound : 'the file has no mesh: only the skeleton is read');
    return { joints, mesh: null, warnings };
  }
  const count = meshes.reduce((a, m) => a + m.geometry.attributes.position.count, 0);
  const limit = merge ? CORNERS_PER_VERTEX * maxVertices : maxVertices;
  if (count > limit) throw tooManyVertices(file, merge ? `over ${maxVertices}` : count, maxVertices);
  for (const m of meshes) {
    const d = bindDeviation(m, unitMeters);
    const tol = RIG_LIMITS.bindTolerance;
    if (d.metres > tol.metres || d.degrees > tol.degrees) {
      warnings.push(
        `${m.name || 'a mesh'} was bound in another pose than the rest pose ` +
          `(up to ${(d.metres * 1000).toFixed(1)} mm, ${d.degrees.toFixed(1)} degrees): ` +
          'it is shown deformed into the rest pose',
      );
    }
  }
  const hasNormals = meshes.every((m) => m.geometry.attributes.normal);
  let out = {
    count: 0,
    positions: new Float32Array(3 * count),
    normals: hasNormals ? new Float32Array(3 * count) : null,
    skinIndex: new Uint16Array(4 * count),
    skinWeight: new Float32Array(4 * count),
    indices: [],
  };
  for (const m of meshes) appendMesh(m, skeleton, C, out, warnings);
  out = merge ? mergeCorners(out) : { ...out, indices: Uint32Array.from(out.indices) };
  const vertices = out.positions.length / 3;
  if (vertices > maxVertices) throw tooManyVertices(file, vertices, maxVertices);
  if (unskinned) warnings.push(`${unskinned} meshes not skinned to the skeleton are left out`);
  return {
    joints,
    mesh: {
      positions: out.positions,
      normals: out.normals,
      indices: out.indices,
      skinIndex: out.skinIndex,
      skinWeight: out.skinWeight,
      inverseBind: inverseBinds(joints),
    },
    warnings,
  };
}

/** Inverse of each joint's rigid restWorld matrix, column-major, 16 per joint. */
export function inverseBinds(joints) {
  const out = new Float32Array(16 * joints.length);
  const m = new Matrix4();
  joints.forEach((j, i) => {
    m.compose(new Vector3(...j.restWorld.position), new Quaternion(...j.restWorld.quaternion), new Vector3(1, 1, 1));
    out.set(m.invert().elements, 16 * i);
  });
  return out;
}

// Props' files -> a plain Prop (core/scene/prop.js): a GLB/glTF or an FBX (prop-fbx.js) with a mesh
// (its node placed in the scene, animated when an animation moves that node), or a BVH with a single root (its motion;
// the box spans its rest joints: the root and its End Sites). Pure: bytes in, plain object out.
import { readContainer } from '../rig/gltf-container.js';
import { quatToMatrix } from '../rig/rig.js';
import { parseBVH } from './bvh.js';
import { fbxProp } from './prop-fbx.js';
import { FormatError } from './errors.js';
import { jointLocalTransform } from '../scene/fk.js';
import { meshShape } from '../scene/prop-shape.js';

const MIN_EDGE_M = 0.02; // a flat prop (a wall drawn as a plane) still has a box to keep limbs out of
const MAX_FRAMES = 100000;
const MAX_HULL_VERTICES = 200000; // a bigger mesh collides as its box (the hull would take seconds)

export function propFormat(fileName) {
  const ext = fileName.toLowerCase().replace(/^.*\./, '');
  return ['glb', 'gltf', 'fbx', 'bvh'].includes(ext) ? ext : null;
}

/**
 * readPropFile(bytes, fileName, { fps = 30, unitMeters = 1 }) -> Prop. fps: the rate an animated
 * glTF node is sampled at (the scene's); unitMeters: a BVH prop's units (the capture's).
 * kind defaults to 'moving' for an animated prop, 'fixed' for a static one; scaleWith to null.
 */
export function readPropFile(bytes, fileName, { fps = 30, unitMeters = 1 } = {}) {
  const format = propFormat(fileName);
  if (!format)
    throw new FormatError('unsupported prop file type (expected .glb, .gltf, .fbx or .bvh)', { file: fileName });
  const u8 = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
  const name = fileName.replace(/^.*[\\/]/, '').replace(/\.[^.]*$/, '');
  const prop =
    format === 'bvh'
      ? bvhProp(u8, fileName, unitMeters)
      : format === 'fbx'
        ? fbxMinimum(fbxProp(u8, fileName, { fps, maxFrames: MAX_FRAMES }))
        : gltfProp(u8, fileName, fps);
  // a mesh: sample points over its hull and the hull's planes (core/scene/prop-shape.js)
  const { vertices, ...rest } = prop;
  const shape = meshShape(vertices, rest.box);
  return { name, source: { file: fileName, format }, scaleWith: null, ...rest, ...(shape ?? {}) };
}

function minimumEdges(box) {
  for (let k = 0; k < 3; k++) {
    const grow = Math.max(0, MIN_EDGE_M - (box.max[k] - box.min[k])) / 2;
    box.min[k] -= grow;
    box.max[k] += grow;
  }
  return box;
}

function fbxMinimum(prop) {
  return { ...prop, box: minimumEdges(prop.box) };
}

function bvhProp(u8, file, unitMeters) {
  const ch = parseBVH(new TextDecoder().decode(u8), { file, unitMeters, keepRestFrame: true });
  const moving = ch.joints.filter((j) => !j.isEndSite);
  if (moving.length !== 1)
    throw new FormatError(`a BVH prop has a single root joint (this one has ${moving.length} joints)`, { file });
  const root = ch.joints[0];
  const box = { min: [0, 0, 0], max: [0, 0, 0] };
  for (const j of ch.joints)
    if (j.isEndSite)
      for (let k = 0; k < 3; k++) {
        box.min[k] = Math.min(box.min[k], j.offset[k] * unitMeters);
        box.max[k] = Math.max(box.max[k], j.offset[k] * unitMeters);
      }
  const pose = new Float64Array(ch.frameCount * 12);
  const R = new Float64Array(9),
    t = new Float64Array(3);
  for (let f = 0; f < ch.frameCount; f++) {
    jointLocalTransform(
      { ...root, offset: [0, 0, 0] },
      ch.motion.subarray(f * ch.channelCount, (f + 1) * ch.channelCount),
      R,
      t,
    );
    pose.set(R, f * 12);
    for (let k = 0; k < 3; k++) pose[f * 12 + 9 + k] = (t[k] + root.offset[k]) * unitMeters;
  }
  return {
    kind: ch.frameCount > 1 ? 'moving' : 'fixed',
    box: minimumEdges(box),
    frameTime: ch.frameTime,
    frameCount: ch.frameCount,
    pose,
  };
}

// ---- glTF ----

const COMPONENTS = { SCALAR: 1, VEC3: 3, VEC4: 4 };

function accessorFloats(json, bin, index, file) {
  const a = json.accessors?.[index];
  const fail = (why) => new FormatError(`accessor ${index} ${why}`, { file });
  if (!a) throw fail('is missing');
  if (a.componentType !== 5126) throw fail('is not float (animations and positions must be float32)');
  const n = COMPONENTS[a.type];
  if (!n) throw fail(`has type ${a.type}`);
  const view = json.bufferViews?.[a.bufferView];
  if (!view || !bin) throw fail('has no data');
  const stride = view.byteStride ?? 4 * n;
  const start = (view.byteOffset ?? 0) + (a.byteOffset ?? 0);
  if (start + stride * (a.count - 1) + 4 * n > bin.length) throw fail('runs past its buffer');
  const dv = new DataView(bin.buffer, bin.byteOffset, bin.byteLength);
  const out = new Float64Array(a.count * n);
  for (let i = 0; i < a.count; i++)
    for (let k = 0; k < n; k++) out[i * n + k] = dv.getFloat32(start + i * stride + 4 * k, true);
  return { values: out, n, count: a.count };
}

// a node's local transform as a 4x4 column-major matrix (glTF's layout)
function nodeMatrix(node, trs = {}) {
  if (node.matrix && !trs.t && !trs.r && !trs.s) return node.matrix;
  const t = trs.t ?? node.translation ?? [0, 0, 0],
    r = trs.r ?? node.rotation ?? [0, 0, 0, 1],
    s = trs.s ?? node.scale ?? [1, 1, 1];
  const R = quatToMatrix(r);
  return [
    R[0] * s[0],
    R[3] * s[0],
    R[6] * s[0],
    0,
    R[1] * s[1],
    R[4] * s[1],
    R[7] * s[1],
    0,
    R[2] * s[2],
    R[5] * s[2],
    R[8] * s[2],
    0,
    t[0],
    t[1],
    t[2],
    1,
  ];
}

function mul4(a, b) {
  const o = new Array(16).fill(0);
  for (let c = 0; c < 4; c++)
    for (let r = 0; r < 4; r++) for (let k = 0; k < 4; k++) o[c * 4 + r] += a[k * 4 + r] * b[c * 4 + k];
  return o;
}

function sampleChannel(times, values, n, path, t) {
  let i = 0;
  while (i + 1 < times.length && times[i + 1] <= t) i++;
  const j = Math.min(i + 1, times.length - 1);
  const w = j > i ? Math.min(1, Math.max(0, (t - times[i]) / (times[j] - times[i]))) : 0;
  const a = Array.from(values.subarray(i * n, i * n + n)),
    b = Array.from(values.subarray(j * n, j * n + n));
  if (path !== 'rotation') return a.map((x, k) => x * (1 - w) + b[k] * w);
  const d = a.reduce((s, x, k) => s + x * b[k], 0);
  const q = a.map((x, k) => x * (1 - w) + (d < 0 ? -b[k] : b[k]) * w); // nlerp: the frames are close
  const len = Math.hypot(...q) || 1;
  return q.map((x) => x / len);
}

function gltfProp(u8, file, fps) {
  let container;
  try {
    container = readContainer(u8, file);
  } catch (e) {
    throw new FormatError(e.message.replace(`${file}: `, ''), { file });
  }
  const { json, bin } = container;
  const nodes = json.nodes ?? [];
  const index = nodes.findIndex((n) => n.mesh !== undefined);
  if (index < 0) throw new FormatError('has no mesh to use as a prop', { file });
  const box = { min: [Infinity, Infinity, Infinity], max: [-Infinity, -Infinity, -Infinity] };
  const vertices = [];
  for (const prim of json.meshes?.[nodes[index].mesh]?.primitives ?? []) {
    const a = json.accessors?.[prim.attributes?.POSITION];
    if (!a?.min || !a?.max) throw new FormatError('its mesh positions have no min/max (glTF requires them)', { file });
    for (let k = 0; k < 3; k++) {
      box.min[k] = Math.min(box.min[k], a.min[k]);
      box.max[k] = Math.max(box.max[k], a.max[k]);
    }
    if (a.count <= MAX_HULL_VERTICES)
      vertices.push(...accessorFloats(json, bin, prim.attributes.POSITION, file).values);
  }
  if (!Number.isFinite(box.min[0])) throw new FormatError('its mesh has no positions', { file });
  const parent = new Map();
  nodes.forEach((n, i) => (n.children ?? []).forEach((c) => parent.set(c, i)));
  const channels = {};
  for (const ch of json.animations?.[0]?.channels ?? []) {
    if (ch.target?.node !== index || !['translation', 'rotation', 'scale'].includes(ch.target.path)) continue;
    const sampler = json.animations[0].samplers[ch.sampler];
    channels[ch.target.path] = {
      times: accessorFloats(json, bin, sampler.input, file).values,
      ...accessorFloats(json, bin, sampler.output, file),
    };
  }
  const duration = Math.max(0, ...Object.values(channels).map((c) => c.times[c.times.length - 1]));
  const frameCount = Object.keys(channels).length ? Math.floor(duration * fps + 1e-6) + 1 : 1;
  if (frameCount > MAX_FRAMES) throw new FormatError(`its animation is too long (${frameCount} frames)`, { file });
  let above = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  for (let p = parent.get(index); p !== undefined; p = parent.get(p)) above = mul4(nodeMatrix(nodes[p]), above);
  const pose = new Float64Array(frameCount * 12);
  for (let f = 0; f < frameCount; f++) {
    const trs = {};
    if (channels.translation)
      trs.t = sampleChannel(channels.translation.times, channels.translation.values, 3, 'translation', f / fps);
    if (channels.rotation)
      trs.r = sampleChannel(channels.rotation.times, channels.rotation.values, 4, 'rotation', f / fps);
    if (channels.scale) trs.s = sampleChannel(channels.scale.times, channels.scale.values, 3, 'scale', f / fps);
    const m = mul4(above, nodeMatrix(nodes[index], trs));
    for (let r = 0; r < 3; r++) {
      for (let c = 0; c < 3; c++) pose[f * 12 + 3 * r + c] = m[c * 4 + r];
      pose[f * 12 + 9 + r] = m[12 + r];
    }
  }
  // a scaled node: the scale goes into the box, the pose keeps a rotation
  const sx = Math.hypot(pose[0], pose[3], pose[6]),
    sy = Math.hypot(pose[1], pose[4], pose[7]),
    sz = Math.hypot(pose[2], pose[5], pose[8]);
  const sc = [sx, sy, sz];
  for (let f = 0; f < frameCount; f++)
    for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) pose[f * 12 + 3 * r + c] /= sc[c] || 1;
  for (let k = 0; k < 3; k++) {
    box.min[k] *= sc[k];
    box.max[k] *= sc[k];
  }
  return {
    kind: frameCount > 1 ? 'moving' : 'fixed',
    box: minimumEdges(box),
    frameTime: 1 / fps,
    frameCount,
    pose,
    vertices: Float64Array.from(vertices, (v, i) => v * sc[i % 3]),
  };
}

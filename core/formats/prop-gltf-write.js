// A prop -> GLB: one node with its box as a mesh, and (when it moves) an animation of that
// node's translation and rotation at the prop's frames. The editor's export, the CLI's and the
// test-data generator write props with it; readPropFile reads it back.

const pad4 = (n) => (n + 3) & ~3;

function matrixToQuat(m) {
  const [a, b, c, d, e, f, g, h, i] = m;
  const tr = a + e + i;
  let q;
  if (tr > 0) {
    const s = 0.5 / Math.sqrt(tr + 1);
    q = [(h - f) * s, (c - g) * s, (d - b) * s, 0.25 / s];
  } else if (a > e && a > i) {
    const s = 2 * Math.sqrt(1 + a - e - i);
    q = [0.25 * s, (b + d) / s, (c + g) / s, (h - f) / s];
  } else if (e > i) {
    const s = 2 * Math.sqrt(1 + e - a - i);
    q = [(b + d) / s, 0.25 * s, (f + h) / s, (c - g) / s];
  } else {
    const s = 2 * Math.sqrt(1 + i - a - e);
    q = [(c + g) / s, (f + h) / s, 0.25 * s, (d - b) / s];
  }
  const n = Math.hypot(...q);
  return q.map((x) => x / n);
}

// the 24 vertices (4 per face, own normals) and 36 indices of a box
function boxMesh(box) {
  const pos = [],
    nor = [],
    idx = [];
  for (let k = 0; k < 3; k++)
    for (const side of [0, 1]) {
      const u = (k + 1) % 3,
        v = (k + 2) % 3,
        base = pos.length / 3;
      for (const [a, b] of [
        [0, 0],
        [1, 0],
        [1, 1],
        [0, 1],
      ]) {
        const p = [0, 0, 0];
        p[k] = side ? box.max[k] : box.min[k];
        p[u] = a ? box.max[u] : box.min[u];
        p[v] = b ? box.max[v] : box.min[v];
        pos.push(...p);
        const n = [0, 0, 0];
        n[k] = side ? 1 : -1;
        nor.push(...n);
      }
      idx.push(...(side ? [0, 1, 2, 0, 2, 3] : [0, 2, 1, 0, 3, 2]).map((x) => x + base));
    }
  return { pos: Float32Array.from(pos), nor: Float32Array.from(nor), idx: Uint16Array.from(idx) };
}

/** writePropGLB(prop, { poses, frameTime }) -> Uint8Array. poses: Float64Array(frames * 12), default prop.pose. */
export function writePropGLB(prop, { poses = prop.pose, frameTime = prop.frameTime } = {}) {
  const frames = poses.length / 12;
  const mesh = boxMesh(prop.box);
  const parts = [];
  const views = [],
    accessors = [];
  let offset = 0;
  const addView = (typed, target) => {
    const bytes = new Uint8Array(typed.buffer, typed.byteOffset, typed.byteLength);
    views.push({ buffer: 0, byteOffset: offset, byteLength: bytes.length, ...(target ? { target } : {}) });
    parts.push({ offset, bytes });
    offset = pad4(offset + bytes.length);
    return views.length - 1;
  };
  const addAccessor = (typed, type, componentType, extra = {}) => {
    accessors.push({
      bufferView: addView(typed, extra.target),
      componentType,
      count: typed.length / { SCALAR: 1, VEC3: 3, VEC4: 4 }[type],
      type,
      ...extra.fields,
    });
    return accessors.length - 1;
  };
  const position = addAccessor(mesh.pos, 'VEC3', 5126, {
    target: 34962,
    fields: { min: [...prop.box.min], max: [...prop.box.max] },
  });
  const normal = addAccessor(mesh.nor, 'VEC3', 5126, { target: 34962 });
  const indices = addAccessor(mesh.idx, 'SCALAR', 5123, { target: 34963 });
  const node = {
    name: prop.name,
    mesh: 0,
    translation: Array.from(poses.subarray(9, 12)),
    rotation: matrixToQuat(poses.subarray(0, 9)),
  };
  const json = {
    asset: { version: '2.0', generator: 'Duet' },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [node],
    meshes: [{ name: prop.name, primitives: [{ attributes: { POSITION: position, NORMAL: normal }, indices }] }],
    accessors,
    bufferViews: views,
    buffers: [],
    extras: { duet: { kind: prop.kind, scaleWith: prop.scaleWith } },
  };
  if (frames > 1) {
    const times = Float32Array.from({ length: frames }, (_, f) => f * frameTime);
    const tr = new Float32Array(frames * 3),
      rot = new Float32Array(frames * 4);
    let prev = null;
    for (let f = 0; f < frames; f++) {
      tr.set(poses.subarray(f * 12 + 9, f * 12 + 12), f * 3);
      let q = matrixToQuat(poses.subarray(f * 12, f * 12 + 9));
      if (prev && q.reduce((s, x, k) => s + x * prev[k], 0) < 0) q = q.map((x) => -x); // no flip between frames
      rot.set(q, f * 4);
      prev = q;
    }
    const input = addAccessor(times, 'SCALAR', 5126, { fields: { min: [0], max: [times[frames - 1]] } });
    const t = addAccessor(tr, 'VEC3', 5126),
      r = addAccessor(rot, 'VEC4', 5126);
    json.animations = [
      {
        name: `${prop.name} motion`,
        samplers: [
          { input, output: t },
          { input, output: r },
        ],
        channels: [
          { sampler: 0, target: { node: 0, path: 'translation' } },
          { sampler: 1, target: { node: 0, path: 'rotation' } },
        ],
      },
    ];
  }
  const bin = new Uint8Array(pad4(offset));
  for (const p of parts) bin.set(p.bytes, p.offset);
  json.buffers = [{ byteLength: bin.length }];
  const text = new TextEncoder().encode(JSON.stringify(json));
  const jsonLength = pad4(text.length);
  const out = new Uint8Array(12 + 8 + jsonLength + 8 + bin.length);
  const dv = new DataView(out.buffer);
  dv.setUint32(0, 0x46546c67, true);
  dv.setUint32(4, 2, true);
  dv.setUint32(8, out.length, true);
  dv.setUint32(12, jsonLength, true);
  dv.setUint32(16, 0x4e4f534a, true);
  out.set(text, 20);
  out.fill(0x20, 20 + text.length, 20 + jsonLength);
  dv.setUint32(20 + jsonLength, bin.length, true);
  dv.setUint32(24 + jsonLength, 0x004e4942, true);
  out.set(bin, 28 + jsonLength);
  return out;
}

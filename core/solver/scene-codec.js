// The scene buffer that crosses into the engine (DUETSCN2), declared once: SCENE_LAYOUT lists its
// sections in byte order, little-endian, no padding (positions start at byte 40, a multiple of 8).
// The two codecs follow it: encodeSolverInput (solver-input.js) writes it, the engine's
// decodeScene / encodeScene (wasm/src/api/solver_codec.cpp) read and write it. readScene below
// reads any buffer by the layout alone; tests/cross/scene-codec.test.js checks that the JS
// encoder, the C++ decoder + encoder and this reader agree byte for byte and value for value.
// A new field of the fixed part: append an entry here (and to both codecs), never reorder. After the
// characters come the optional tagged sections of SCENE_SECTIONS, each "TAG" + i32 byte length + its
// fields, in any order; their tags and limits reach the C++ decoder through the generated
// scene_layout.h (scripts/gen-engine-headers.mjs), so a new section is an entry there too.
// SPDX-License-Identifier: GPL-3.0-or-later

export const SCENE_MAGIC = 'DUETSCN2';

// A field: { name, type: 'i32' | 'f64' } once; { count: (the values read so far) -> n } makes it an
// array; { record: [fields] } an array of records whose counts may read the record's own fields.
export const SCENE_LAYOUT = [
  { name: 'frames', type: 'i32' },
  { name: 'vertices', type: 'i32' },
  { name: 'characterCount', type: 'i32' },
  { name: 'boneCount', type: 'i32' },
  { name: 'fps', type: 'f64', unit: 'frames per second' },
  { name: 'floorY', type: 'f64', unit: 'metres' },
  { name: 'positions', type: 'f64', unit: 'metres, frame-major, x y z', count: (h) => h.frames * h.vertices * 3 },
  { name: 'vertexCharacter', type: 'i32', count: (h) => h.vertices },
  {
    name: 'bones',
    count: (h) => h.boneCount,
    record: [
      { name: 'a', type: 'i32' },
      { name: 'b', type: 'i32' },
      { name: 'character', type: 'i32' },
      { name: 'segment', type: 'i32', unit: 'index in SEGMENTS (body-model.js)' },
      { name: 'radius', type: 'f64', unit: 'metres' },
      { name: 'mass', type: 'f64', unit: 'share of the body mass' },
      { name: 'lengthScale', type: 'f64', unit: "target rest length / the capture's" },
    ],
  },
  {
    name: 'characters',
    count: (h) => h.characterCount,
    record: [
      { name: 'root', type: 'i32' },
      { name: 'footCount', type: 'i32' },
      {
        name: 'feet',
        count: (c) => c.footCount,
        record: [
          { name: 'ankle', type: 'i32' },
          { name: 'toe', type: 'i32' },
        ],
      },
    ],
  },
];

// The optional sections: { tag (4 ASCII letters), name (the scene's key readScene fills), cpp (the
// generated constants' prefix), fields }; a field's { min, max } are the decoders' limits.
export const SCENE_SECTIONS = [
  {
    tag: 'RSHP',
    name: 'shapeClusters',
    cpp: 'Shapes',
    doc: "the target rigs' rigid shapes (ShapeCluster, wasm/src/solver/types.h)",
    fields: [
      { name: 'clusterCount', type: 'i32', min: 0, max: 100000 },
      {
        name: 'clusters',
        count: (s) => s.clusterCount,
        record: [
          { name: 'character', type: 'i32' },
          { name: 'root', type: 'i32', unit: 'vertex' },
          { name: 'pointCount', type: 'i32', min: 1, max: 64 },
          {
            name: 'points',
            count: (c) => c.pointCount,
            record: [
              { name: 'vertex', type: 'i32' },
              { name: 'segment', type: 'i32', unit: 'index in SEGMENTS (body-model.js)' },
              { name: 'offset', type: 'f64', unit: "metres, x y z in the segment's frame", count: () => 3 },
            ],
          },
        ],
      },
    ],
  },
  {
    tag: 'PROP',
    name: 'props',
    cpp: 'Props',
    doc: 'the props (Prop, wasm/src/solver/types.h)',
    fields: [
      { name: 'propCount', type: 'i32', min: 0, max: 64 },
      {
        name: 'props',
        count: (s) => s.propCount,
        record: [
          { name: 'character', type: 'i32', unit: 'the character index the prop is solved as' },
          { name: 'fixed', type: 'i32', unit: '1 fixed in the world, 0 moving' },
          { name: 'scaleWith', type: 'i32', unit: 'the character whose scale it follows, -1 none' },
          { name: 'pointCount', type: 'i32', min: 8, max: 4096 },
          { name: 'points', type: 'i32', unit: 'vertex', count: (p) => p.pointCount },
          { name: 'planeCount', type: 'i32', min: 0, max: 4096 },
          {
            name: 'planes',
            type: 'f64',
            unit: "hull planes a.s <= b as a_x a_y a_z b, s the point's fractions on the prop's box",
            count: (p) => p.planeCount * 4,
          },
        ],
      },
    ],
  },
  {
    tag: 'CRAD',
    name: 'captureRadii',
    cpp: 'CaptureRadii',
    doc: "the capture's own capsule radii (Bone::captureRadius), written where a rig's skin changed a radius",
    fields: [
      { name: 'boneCount', type: 'i32', unit: "equal to the scene's bones" },
      { name: 'radii', type: 'f64', unit: 'metres, per bone', count: (s) => s.boneCount },
    ],
  },
];

const SIZE = { i32: 4, f64: 8 };

/**
 * readScene(bytes) -> { frames, vertices, ..., bones: [...], characters: [...], and per optional section
 * present its name: { clusterCount, clusters } ... } by SCENE_LAYOUT and SCENE_SECTIONS; throws on a bad buffer.
 */
export function readScene(bytes) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const magic = String.fromCharCode(...bytes.subarray(0, 8));
  if (magic !== SCENE_MAGIC) throw new Error(`not a ${SCENE_MAGIC} scene buffer (magic '${magic}')`);
  let o = 8;
  const one = (type) => {
    if (o + SIZE[type] > bytes.byteLength) throw new Error(`scene buffer ends early at byte ${o}`);
    const v = type === 'i32' ? dv.getInt32(o, true) : dv.getFloat64(o, true);
    o += SIZE[type];
    return v;
  };
  const read = (fields, into) => {
    for (const f of fields) {
      if (!f.count) into[f.name] = one(f.type);
      else if (f.record) into[f.name] = Array.from({ length: f.count(into) }, () => read(f.record, {}));
      else {
        const n = f.count(into),
          out = f.type === 'i32' ? new Int32Array(n) : new Float64Array(n);
        for (let k = 0; k < n; k++) out[k] = one(f.type);
        into[f.name] = out;
      }
    }
    return into;
  };
  const scene = read(SCENE_LAYOUT, {});
  while (o < bytes.byteLength) {
    if (o + 8 > bytes.byteLength) throw new Error(`scene buffer has ${bytes.byteLength - o} trailing bytes`);
    const tag = String.fromCharCode(...bytes.subarray(o, o + 4));
    o += 4;
    const length = one('i32'),
      end = o + length;
    const section = SCENE_SECTIONS.find((x) => x.tag === tag);
    if (!section) throw new Error(`scene buffer has an unknown section '${tag}'`);
    if (length < 0 || end > bytes.byteLength) throw new Error(`scene section ${tag} ends early`);
    scene[section.name] = read(section.fields, {});
    if (o !== end) throw new Error(`scene section ${tag} has the wrong length (${o - end + length} of ${length})`);
  }
  return scene;
}

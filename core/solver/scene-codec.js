// The scene buffer that crosses into the engine (DUETSCN2), declared once: SCENE_LAYOUT lists its
// sections in byte order, little-endian, no padding (positions start at byte 40, a multiple of 8).
// The two codecs follow it: encodeSolverInput (solver-input.js) writes it, the engine's
// decodeScene / encodeScene (wasm/src/api/solver_codec.cpp) read and write it. readScene below
// reads any buffer by the layout alone; tests/cross/scene-codec.test.js checks that the JS
// encoder, the C++ decoder + encoder and this reader agree byte for byte and value for value.
// A new field of the fixed part: append an entry here (and to both codecs), never reorder. After the
// characters come the optional tagged sections of SCENE_SECTIONS, each "TAG" + i32 byte length + its
// fields, in any order; both codecs walk their declaration (the C++ one generated from it), so a new
// section or field is an entry there and nothing else.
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

// The optional sections, each declared once here and walked by both codecs: readScene and writeSceneSection
// below, and the engine's decoder and encoder, which scripts/gen-engine-headers.mjs generates from this
// (scene_sections.inc, included by wasm/src/api/scene_sections.cpp). A new field is one line in its record.
// A section: { tag (4 ASCII letters), name (the scene's key readScene fills), cpp (the generated functions'
// and constants' name), doc, from (the solver input -> the section's source object, null: not written),
// cppPresent (C++: whether SceneInput s has it), fields }. A field: { name, type: 'i32' | 'f64', unit }, and
//   lengthOf: 'NAME'  it is the length of its record's array field NAME (per: values per item of it);
//   record: [fields]  an array of records (cppType: their C++ struct);
//   fixed: N          an array of N values (std::array); an array of scalars is one a lengthOf names;
//   min, max          the decoders' limits; check: 'vertex' | 'character' | 'segment' | 'radius' (a C++
//                     check of api/scene_sections.cpp); equals: 'bones' (C++: the scene's count of those);
//   js                the value from the JS source object (default: its property NAME);
//   cpp               the C++ member (default NAME); cppType 'bool' (an i32 0/1 in the buffer);
//   group: G          C++ holds the values in std::array<double, G>s; over: 'bones' one value per
//                     existing s.bones entry (cppGet: the C++ function that writes it).
export const SCENE_SECTIONS = [
  {
    tag: 'RSHP',
    name: 'shapeClusters',
    cpp: 'Shapes',
    doc: "the target rigs' rigid shapes (ShapeCluster, wasm/src/solver/types.h)",
    from: (input) => (input.shapeClusters?.length ? { clusters: input.shapeClusters } : null),
    cppPresent: '!s.shapeClusters.empty()',
    fields: [
      { name: 'clusterCount', type: 'i32', min: 0, max: 100000, lengthOf: 'clusters' },
      {
        name: 'clusters',
        cpp: 'shapeClusters',
        cppType: 'ShapeCluster',
        record: [
          { name: 'character', type: 'i32', check: 'character' },
          { name: 'root', type: 'i32', unit: 'vertex', check: 'vertex' },
          { name: 'pointCount', type: 'i32', min: 1, max: 64, lengthOf: 'points' },
          {
            name: 'points',
            cppType: 'ShapePoint',
            record: [
              { name: 'vertex', type: 'i32', check: 'vertex' },
              { name: 'segment', type: 'i32', unit: 'index in SEGMENTS (body-model.js)', check: 'segment' },
              { name: 'offset', type: 'f64', unit: "metres, x y z in the segment's frame", fixed: 3 },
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
    from: (input) => (input.props?.length ? { props: input.props } : null),
    cppPresent: '!s.props.empty()',
    fields: [
      { name: 'propCount', type: 'i32', min: 0, max: 64, lengthOf: 'props' },
      {
        name: 'props',
        cppType: 'Prop',
        record: [
          { name: 'character', type: 'i32', unit: 'the character index the prop is solved as' },
          {
            name: 'fixed',
            type: 'i32',
            unit: '1 fixed in the world, 0 moving',
            js: (p) => (p.fixed ? 1 : 0),
            cppType: 'bool',
          },
          { name: 'scaleWith', type: 'i32', unit: 'the character whose scale it follows, -1 none' },
          { name: 'pointCount', type: 'i32', min: 8, max: 4096, unit: 'sample points', lengthOf: 'points' },
          { name: 'points', type: 'i32', unit: 'vertex' },
          { name: 'planeCount', type: 'i32', min: 0, max: 4096, unit: 'hull planes', lengthOf: 'planes', per: 4 },
          {
            name: 'planes',
            type: 'f64',
            unit: "hull planes a.s <= b as a_x a_y a_z b, s the point's fractions on the prop's box",
            js: (p) => p.hull ?? [],
            cpp: 'hull',
            group: 4,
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
    // the capture's own radius where it differs; else each is the radius
    from: (input) =>
      input.bones.some((b) => (b.captureRadius ?? b.radius) !== b.radius)
        ? { radii: input.bones.map((b) => b.captureRadius ?? b.radius) }
        : null,
    cppPresent: 'std::any_of(s.bones.begin(), s.bones.end(), [](const Bone& b) { return b.captureRadius >= 0; })',
    fields: [
      { name: 'boneCount', type: 'i32', unit: "equal to the scene's bones", lengthOf: 'radii', equals: 'bones' },
      {
        name: 'radii',
        type: 'f64',
        unit: 'metres, per bone',
        over: 'bones',
        cpp: 'captureRadius',
        cppGet: 'captureRadiusOrRadius',
        check: 'radius',
      },
    ],
  },
];

/** The number of values (or records) of array field f in `record` (its lengthOf sibling's value x per). */
function arrayLength(fields, f, record) {
  if (f.fixed) return f.fixed;
  const n = fields.find((g) => g.lengthOf === f.name);
  return n ? record[n.name] * (n.per ?? 1) : 0;
}
const isArray = (fields, f) => !!(f.record || f.fixed || fields.some((g) => g.lengthOf === f.name));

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
      const count = f.count ? f.count(into) : isArray(fields, f) ? arrayLength(fields, f, into) : null;
      if (count === null) into[f.name] = one(f.type);
      else if (f.record) into[f.name] = Array.from({ length: count }, () => read(f.record, {}));
      else {
        const n = count,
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

/**
 * writeSceneSection(section, input) -> the section's bytes ("TAG", i32 byte length, its fields in the
 * declared order) for the solver input, or null when the input has none of it (section.from).
 */
export function writeSceneSection(section, input) {
  const source = section.from(input);
  if (!source) return null;
  const values = []; // [type, value] in byte order
  const valueOf = (f, obj) => (f.js ? f.js(obj) : obj[f.name]);
  const walk = (fields, obj) => {
    for (const f of fields) {
      if (f.lengthOf) {
        const list = valueOf(
          fields.find((g) => g.name === f.lengthOf),
          obj,
        );
        values.push(['i32', list.length / (f.per ?? 1)]);
      } else if (f.record) for (const r of valueOf(f, obj)) walk(f.record, r);
      else if (isArray(fields, f)) for (const x of valueOf(f, obj)) values.push([f.type, x]);
      else values.push([f.type, valueOf(f, obj)]);
    }
  };
  walk(section.fields, source);
  const length = values.reduce((n, [type]) => n + SIZE[type], 0);
  const bytes = new Uint8Array(8 + length);
  const dv = new DataView(bytes.buffer);
  for (let k = 0; k < 4; k++) bytes[k] = section.tag.charCodeAt(k);
  dv.setInt32(4, length, true);
  let o = 8;
  for (const [type, v] of values) {
    if (type === 'i32') dv.setInt32(o, v, true);
    else dv.setFloat64(o, v, true);
    o += SIZE[type];
  }
  return bytes;
}

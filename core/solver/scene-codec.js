// The scene buffer that crosses into the engine (DUETSCN2), declared once: SCENE_LAYOUT lists its
// sections in byte order, little-endian, no padding (positions start at byte 40, a multiple of 8).
// The two codecs follow it: encodeSolverInput (solver-input.js) writes it, the engine's
// decodeScene / encodeScene (wasm/src/api/solver_codec.cpp) read and write it. readScene below
// reads any buffer by the layout alone; tests/cross/scene-codec.test.js checks that the JS
// encoder, the C++ decoder + encoder and this reader agree byte for byte and value for value.
// A new section: append an entry here (and to both codecs), never reorder. Optional tagged
// sections follow the characters (solver_codec.h): RSHP, PROP, and CRAD (the capture's own capsule
// radii: i32 bones, f64 per bone; written only where a rig's skin changed a radius).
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

const SIZE = { i32: 4, f64: 8 };

/** readScene(bytes) -> { frames, vertices, ..., bones: [...], characters: [...] } by SCENE_LAYOUT; throws on a bad buffer. */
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
  if (o !== bytes.byteLength) throw new Error(`scene buffer has ${bytes.byteLength - o} trailing bytes`);
  return scene;
}

// The few FBX values three's FBXLoader parses but does not hand out: GlobalSettings (unit
// scale, axes, frame rate), the animation stacks (takes) in file order with their time spans,
// and where the Model names and types and the UpAxis value sit in the bytes (so fbx.js can
// make the loader's node names unique and keep it from touching the DOM or the axes); and each
// Geometry's control-point count, read from its array header (so the rig reader can refuse an
// oversized mesh before the loader decodes it).
//
// This is not an FBX parser: it walks the node records only far enough to reach those few
// records and skips everything else (geometry, curves, arrays) by the records' own lengths.
// The loader does the real parsing. Binary (FBX 6.1-7.x) and ASCII (7.x) layouts.

import { FormatError } from './errors.js';

export const BINARY_MAGIC = 'Kaydara FBX Binary  \0';

/** FBX TimeMode enum (FbxTime::EMode) -> frames per second; 0 and 14 use CustomFrameRate. */
export const TIME_MODE_FPS = {
  1: 120,
  2: 100,
  3: 60,
  4: 50,
  5: 48,
  6: 30,
  7: 30,
  8: 30 / 1.001,
  9: 30 / 1.001,
  10: 25,
  11: 24,
  12: 1000,
  13: 24 / 1.001,
  15: 96,
  16: 72,
  17: 60 / 1.001,
  18: 120 / 1.001,
};

/** FBX time ticks per second (KTime). */
export const KTIME_PER_SECOND = 46186158000;

function latin1(u8, from = 0, to = u8.length) {
  let s = '';
  for (let i = from; i < to; i += 8192) s += String.fromCharCode.apply(null, u8.subarray(i, Math.min(to, i + 8192)));
  return s;
}

export function isBinaryFBX(u8) {
  return u8.length >= 27 && latin1(u8, 0, 21) === BINARY_MAGIC;
}

/** An ASCII FBX starts (after comments) with FBXHeaderExtension or names FBXVersion early. */
export function isAsciiFBX(u8) {
  const head = latin1(u8, 0, Math.min(u8.length, 4096));
  if (head.indexOf('\0') !== -1) return false;
  return /^\s*(;[^\n]*\n\s*)*FBXHeaderExtension\s*:/.test(head) || /^\s*;\s*FBX \d/.test(head);
}

/**
 * readFBXHeader(u8, file) -> {
 *   format: 'binary' | 'ascii', version,
 *   globals: { [name]: number | string },   // GlobalSettings Properties70 scalars
 *   stacks: [{ name, localStart, localStop }], // seconds; file order
 *   models: [{ id, name, type, at, length, typeAt }], // name bytes at [at, at + length)
 *   geometries: [{ id, vertices }],            // control points (Vertices values / 3)
 *   patches: { upAxis: { at, length, value } | null },
 * }
 */
export function readFBXHeader(u8, file = '') {
  if (isBinaryFBX(u8)) return readBinary(u8, file);
  if (isAsciiFBX(u8)) return readAscii(u8, file);
  throw new FormatError('not an FBX file (neither the binary FBX signature nor an ASCII FBX header)', { file });
}

// ---------------------------------------------------------------- binary

function readBinary(u8, file) {
  const dv = new DataView(u8.buffer, u8.byteOffset, u8.byteLength);
  const version = dv.getUint32(23, true);
  const wide = version >= 7500;
  const headerSize = wide ? 25 : 13;
  const fail = (what) => {
    throw new FormatError(`damaged binary FBX (${what})`, { file });
  };
  const u64 = (at) => dv.getUint32(at, true) + dv.getUint32(at + 4, true) * 2 ** 32;
  const result = {
    format: 'binary',
    version,
    globals: {},
    stacks: [],
    models: [],
    geometries: [],
    patches: { upAxis: null },
  };

  function nodeAt(at) {
    if (at + headerSize > u8.length) fail(`a record runs past the end of the file at byte ${at}`);
    const end = wide ? u64(at) : dv.getUint32(at, true);
    const count = wide ? u64(at + 8) : dv.getUint32(at + 4, true);
    const listLen = wide ? u64(at + 16) : dv.getUint32(at + 8, true);
    const nameLen = u8[at + headerSize - 1];
    const name = latin1(u8, at + headerSize, at + headerSize + nameLen);
    const propsAt = at + headerSize + nameLen;
    if (end !== 0 && (end > u8.length || end < propsAt + listLen)) fail(`bad record length at byte ${at}`);
    return { end, count, name, propsAt, childrenAt: propsAt + listLen };
  }

  function props(node) {
    const out = [];
    let p = node.propsAt;
    for (let k = 0; k < node.count; k++) {
      const type = String.fromCharCode(u8[p]);
      p += 1;
      let value,
        at = p,
        length;
      switch (type) {
        case 'Y':
          value = dv.getInt16(p, true);
          length = 2;
          break;
        case 'C':
          value = u8[p] !== 0;
          length = 1;
          break;
        case 'I':
          value = dv.getInt32(p, true);
          length = 4;
          break;
        case 'F':
          value = dv.getFloat32(p, true);
          length = 4;
          break;
        case 'D':
          value = dv.getFloat64(p, true);
          length = 8;
          break;
        case 'L':
          value = Number(dv.getBigInt64(p, true));
          length = 8;
          break;
        case 'S':
        case 'R': {
          const n = dv.getUint32(p, true);
          at = p + 4;
          length = n;
          if (type === 'S') {
            let stop = at;
            while (stop < at + n && u8[stop] !== 0) stop++;
            value = new TextDecoder().decode(u8.subarray(at, stop));
            out.push({ type, value, at, length: stop - at });
            p = at + n;
            continue;
          }
          value = null;
          break;
        }
        case 'f':
        case 'd':
        case 'l':
        case 'i':
        case 'b':
        case 'c':
          length = 12 + dv.getUint32(p + 8, true);
          value = null;
          break;
        default:
          fail(`unknown property type '${type}'`);
      }
      out.push({ type, value, at, length });
      p = at + length;
      if (p > u8.length) fail('a property runs past the end of the file');
    }
    return out;
  }

  function children(node, visit) {
    let at = node.childrenAt;
    while (at < node.end) {
      const child = nodeAt(at);
      if (child.end === 0) break;
      visit(child);
      at = child.end;
    }
  }

  /** Properties70 / P records of a node -> Map name -> property list (from the 5th on). */
  function properties70(node, onP) {
    children(node, (c) => {
      if (c.name !== 'Properties70') return;
      children(c, (pnode) => {
        if (pnode.name !== 'P') return;
        const pl = props(pnode);
        if (pl.length >= 1) onP(pl[0].value, pl.slice(4));
      });
    });
  }

  let at = 27;
  while (at + headerSize <= u8.length) {
    const node = nodeAt(at);
    if (node.end === 0) break;
    if (node.name === 'GlobalSettings') {
      properties70(node, (name, values) => {
        if (values.length === 1) result.globals[name] = values[0].value;
        if (name === 'UpAxis' && values[0]?.type === 'I') {
          result.patches.upAxis = { at: values[0].at, length: 4, value: values[0].value };
        }
      });
    } else if (node.name === 'Objects') {
      children(node, (obj) => {
        if (obj.name === 'Model') {
          const pl = props(obj);
          if (pl.length >= 2 && pl[1].type === 'S') {
            result.models.push({
              id: pl[0].value,
              name: pl[1].value,
              type: pl[2]?.value ?? '',
              at: pl[1].at,
              length: pl[1].length,
              typeAt: pl[2]?.type === 'S' ? pl[2].at : -1,
            });
          }
        } else if (obj.name === 'Geometry') {
          const pl = props(obj);
          if (pl[2]?.value !== 'Mesh') return; // blend shapes are Geometry too, with sparse Vertices
          children(obj, (c) => {
            // an array property: type byte ('d' or 'f'), then uint32 element count (values not decoded)
            if (c.name === 'Vertices' && c.count >= 1 && (u8[c.propsAt] === 0x64 || u8[c.propsAt] === 0x66)) {
              result.geometries.push({ id: pl[0].value, vertices: dv.getUint32(c.propsAt + 1, true) / 3 });
            }
          });
        } else if (obj.name === 'AnimationStack') {
          const pl = props(obj);
          const stack = { name: pl[1]?.value ?? '', localStart: null, localStop: null };
          properties70(obj, (name, values) => {
            if (name === 'LocalStart' && values[0]) stack.localStart = values[0].value / KTIME_PER_SECOND;
            if (name === 'LocalStop' && values[0]) stack.localStop = values[0].value / KTIME_PER_SECOND;
          });
          result.stacks.push(stack);
        }
      });
    }
    at = node.end;
  }
  return result;
}

// ---------------------------------------------------------------- ASCII

/** Splits an ASCII FBX property list on commas outside quotes; keeps each item's offset. */
function splitValues(text, base) {
  const out = [];
  let i = 0;
  while (i <= text.length) {
    while (i < text.length && (text[i] === ' ' || text[i] === '\t')) i++;
    const start = i;
    if (text[i] === '"') {
      const close = text.indexOf('"', i + 1);
      const stop = close === -1 ? text.length : close;
      out.push({ quoted: true, value: text.slice(i + 1, stop), at: base + i + 1 });
      i = stop + 1;
      while (i < text.length && text[i] !== ',') i++;
    } else {
      let stop = text.indexOf(',', i);
      if (stop === -1) stop = text.length;
      out.push({ quoted: false, value: text.slice(start, stop).trim(), at: base + start });
      i = stop;
    }
    if (text[i] !== ',') break;
    i++;
  }
  return out;
}

function readAscii(u8, file) {
  const text = latin1(u8);
  const result = {
    format: 'ascii',
    version: 0,
    globals: {},
    stacks: [],
    models: [],
    geometries: [],
    patches: { upAxis: null },
  };
  const path = [];
  let stack = null,
    geometryId = null;
  let lineStart = 0;
  while (lineStart < text.length) {
    let lineEnd = text.indexOf('\n', lineStart);
    if (lineEnd === -1) lineEnd = text.length;
    const line = text.slice(lineStart, lineEnd).replace(/\r$/, '');
    const base = lineStart;
    lineStart = lineEnd + 1;
    const trimmed = line.trim();
    if (trimmed === '' || trimmed[0] === ';') continue;
    if (trimmed[0] === '}') {
      path.pop();
      continue;
    }
    const m = /^(\s*)(\w+):(.*)$/.exec(line);
    if (!m) continue; // continuation of a long array
    const key = m[2];
    let rest = m[3];
    const restAt = base + m[1].length + key.length + 1;
    const opens = /\{\s*$/.test(rest.replace(/"[^"]*"/g, '""'));
    if (opens) rest = rest.replace(/\{\s*$/, '');
    const parent = path.join('/');
    if (key === 'FBXVersion' && parent === 'FBXHeaderExtension') result.version = Number(rest.trim());
    if (key === 'Vertices' && parent === 'Objects/Geometry' && geometryId !== null) {
      const count = /^\s*\*(\d+)/.exec(rest);
      if (count) result.geometries.push({ id: geometryId, vertices: Number(count[1]) / 3 });
    }
    if (opens && parent === 'Objects' && key === 'Geometry') {
      const vals = splitValues(rest, restAt); // blend shapes are Geometry too, with sparse Vertices
      geometryId = vals[2]?.value === 'Mesh' ? Number(vals[0]?.value) : null;
    }
    if (key === 'P' && parent.endsWith('Properties70')) {
      const vals = splitValues(rest, restAt);
      const name = vals[0]?.value;
      const values = vals.slice(4);
      if (parent === 'GlobalSettings/Properties70' && values.length === 1) {
        const v = values[0];
        result.globals[name] = v.quoted ? v.value : Number(v.value);
        if (name === 'UpAxis') result.patches.upAxis = { at: v.at, length: v.value.length, value: Number(v.value) };
      } else if (parent === 'Objects/AnimationStack/Properties70' && stack && values[0]) {
        if (name === 'LocalStart') stack.localStart = Number(values[0].value) / KTIME_PER_SECOND;
        if (name === 'LocalStop') stack.localStop = Number(values[0].value) / KTIME_PER_SECOND;
      }
    }
    if (opens && parent === 'Objects' && (key === 'Model' || key === 'AnimationStack')) {
      const vals = splitValues(rest, restAt);
      const raw = vals[1]?.value ?? '';
      const sep = /^\w+::/.exec(raw);
      const skip = sep ? sep[0].length : 0;
      if (key === 'Model') {
        const at = vals[1].at + skip,
          length = raw.length - skip;
        const name = new TextDecoder().decode(u8.subarray(at, at + length));
        result.models.push({
          id: Number(vals[0]?.value),
          name,
          type: vals[2]?.value ?? '',
          at,
          length,
          typeAt: vals[2]?.quoted ? vals[2].at : -1,
        });
      } else {
        stack = { name: raw.slice(skip), localStart: null, localStop: null };
        result.stacks.push(stack);
      }
    }
    if (opens) path.push(key);
  }
  if (!result.version) {
    const v = /FBXVersion:\s*(\d+)/.exec(text);
    if (!v) throw new FormatError('not an FBX file (ASCII, but no FBXVersion in the header)', { file });
    result.version = Number(v[1]);
  }
  return result;
}

/** Frames per second from GlobalSettings (TimeMode, CustomFrameRate); 30 when unstated. */
export function fileFrameRate(globals) {
  const mode = globals.TimeMode;
  const fixed = TIME_MODE_FPS[mode];
  if (fixed) return fixed;
  const custom = globals.CustomFrameRate;
  return custom > 0 ? custom : 30;
}

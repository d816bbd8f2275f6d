// Binary FBX (7.x) -> ASCII FBX 7.x text, node for node, for the ASCII rig fixture: Blender 3.4
// writes only binary FBX and no tool on Debian writes an ASCII FBX with a skin, so the binary
// fixture is rewritten in the text layout Autodesk's SDK uses (tab indentation, 'Class::Name'
// names, '*N { a: ... }' arrays, 'P:' records). Dev tooling only: the product never writes FBX.
//
//   node scripts/fbx-to-ascii.mjs IN.fbx OUT.fbx

import { readFileSync, writeFileSync } from 'node:fs';
import { inflateSync } from 'node:zlib';

const MAGIC = 'Kaydara FBX Binary  \0';
// binary-only top-level records (FileId holds raw bytes; the text layout keeps the creation time
// and creator inside FBXHeaderExtension, and three's text parser expects only blocks at the top)
const SKIP_TOP = new Set(['FileId', 'CreationTime', 'Creator']);
const VALUES_PER_LINE = 16;

/** The shortest decimal that reads back as the same float32 (String() would print its float64 digits). */
function float32Text(v) {
  for (let p = 1; p < 9; p++) {
    const s = v.toPrecision(p);
    if (Math.fround(Number(s)) === v) return String(Number(s));
  }
  return String(v);
}

function parseBinary(u8) {
  const dv = new DataView(u8.buffer, u8.byteOffset, u8.byteLength);
  if (new TextDecoder('latin1').decode(u8.subarray(0, 21)) !== MAGIC) throw new Error('not a binary FBX');
  const version = dv.getUint32(23, true);
  const wide = version >= 7500;
  const u64 = (at) => dv.getUint32(at, true) + dv.getUint32(at + 4, true) * 2 ** 32;
  const headerSize = wide ? 25 : 13;

  function array(at, type) {
    const count = dv.getUint32(at, true),
      encoding = dv.getUint32(at + 4, true),
      length = dv.getUint32(at + 8, true);
    let data = u8.subarray(at + 12, at + 12 + length);
    if (encoding === 1) data = new Uint8Array(inflateSync(data));
    const view = new DataView(data.buffer, data.byteOffset, data.byteLength);
    const size = { f: 4, d: 8, l: 8, i: 4, b: 1, c: 1 }[type];
    const values = [];
    for (let k = 0; k < count; k++) {
      const p = k * size;
      if (type === 'f') values.push(float32Text(view.getFloat32(p, true)));
      else if (type === 'd') values.push(String(view.getFloat64(p, true)));
      else if (type === 'l') values.push(view.getBigInt64(p, true).toString());
      else if (type === 'i') values.push(String(view.getInt32(p, true)));
      else values.push(String(view.getUint8(p)));
    }
    return { values, end: at + 12 + length };
  }

  function node(at) {
    const end = wide ? u64(at) : dv.getUint32(at, true);
    if (end === 0) return null;
    const count = wide ? u64(at + 8) : dv.getUint32(at + 4, true);
    const listLen = wide ? u64(at + 16) : dv.getUint32(at + 8, true);
    const nameLen = u8[at + headerSize - 1];
    const name = new TextDecoder('latin1').decode(u8.subarray(at + headerSize, at + headerSize + nameLen));
    let p = at + headerSize + nameLen;
    const props = [];
    for (let k = 0; k < count; k++) {
      const type = String.fromCharCode(u8[p++]);
      if ('fdlibc'.includes(type)) {
        const a = array(p, type);
        props.push({ type: 'array', values: a.values });
        p = a.end;
        continue;
      }
      switch (type) {
        case 'Y':
          props.push({ type: 'n', v: String(dv.getInt16(p, true)) });
          p += 2;
          break;
        case 'C':
          props.push({ type: 'bool', v: u8[p] ? 'T' : 'F' });
          p += 1;
          break;
        case 'I':
          props.push({ type: 'n', v: String(dv.getInt32(p, true)) });
          p += 4;
          break;
        case 'F':
          props.push({ type: 'n', v: float32Text(dv.getFloat32(p, true)) });
          p += 4;
          break;
        case 'D':
          props.push({ type: 'n', v: String(dv.getFloat64(p, true)) });
          p += 8;
          break;
        case 'L':
          props.push({ type: 'n', v: dv.getBigInt64(p, true).toString() });
          p += 8;
          break;
        case 'S':
        case 'R': {
          const n = dv.getUint32(p, true);
          const bytes = u8.subarray(p + 4, p + 4 + n);
          props.push(type === 'S' ? { type: 'str', v: new TextDecoder().decode(bytes) } : { type: 'raw' });
          p += 4 + n;
          break;
        }
        default:
          throw new Error(`unknown property type ${type} in ${name}`);
      }
    }
    const children = [];
    let c = at + headerSize + nameLen + listLen;
    while (c < end) {
      const child = node(c);
      if (!child) break;
      children.push(child.node);
      c = child.end;
    }
    return { node: { name, props, children, hasList: end > at + headerSize + nameLen + listLen }, end };
  }

  const nodes = [];
  let at = 27;
  while (at + headerSize <= u8.length) {
    const n = node(at);
    if (!n) break;
    nodes.push(n.node);
    at = n.end;
  }
  return { version, nodes };
}

/** 'Name\0\1Class' (binary) -> 'Class::Name' (text). */
function textString(s) {
  const sep = s.indexOf('\u0000\u0001');
  const t = sep >= 0 ? `${s.slice(sep + 2)}::${s.slice(0, sep)}` : s;
  return `"${t.replace(/"/g, '&quot;')}"`;
}

function write(nodes, depth, out) {
  const tab = '\t'.repeat(depth);
  for (const n of nodes) {
    if ((depth === 0 && SKIP_TOP.has(n.name)) || n.props.some((p) => p.type === 'raw')) continue;
    const array = n.props.length === 1 && n.props[0].type === 'array' ? n.props[0].values : null;
    if (array) {
      // long arrays go on over unindented lines ending in ',', as the SDK writes them
      const lines = [];
      for (let k = 0; k < array.length; k += VALUES_PER_LINE) lines.push(array.slice(k, k + VALUES_PER_LINE).join(','));
      out.push(`${tab}${n.name}: *${array.length} {`, `${tab}\ta: ${lines.join(',\n')}`, `${tab}}`);
      continue;
    }
    const values = n.props.map((p) => (p.type === 'str' ? textString(p.v) : p.v)).join(', ');
    if (n.children.length || n.hasList) {
      out.push(`${tab}${n.name}: ${values} {`.replace(': {', ':  {'));
      write(n.children, depth + 1, out);
      out.push(`${tab}}`);
    } else {
      // Properties70 records keep Autodesk's comma layout: quoted fields, then bare numbers
      out.push(`${tab}${n.name}: ${n.name === 'P' ? values.replace(/, (?=[-\d])/g, ',') : values}`);
    }
  }
}

export function fbxToAscii(u8) {
  const { version, nodes } = parseBinary(u8);
  const v = `${Math.floor(version / 1000)}.${Math.floor(version / 100) % 10}.0`;
  const out = [
    `; FBX ${v} project file`,
    '; Converted from binary by Duet scripts/fbx-to-ascii.mjs',
    '; ----------------------------------------------------',
    '',
  ];
  write(nodes, 0, out);
  return out.join('\n') + '\n';
}

if (process.argv[1] && process.argv[1].endsWith('fbx-to-ascii.mjs')) {
  const [input, output] = process.argv.slice(2);
  if (!input || !output) {
    console.error('usage: node scripts/fbx-to-ascii.mjs IN.fbx OUT.fbx');
    process.exit(2);
  }
  writeFileSync(output, fbxToAscii(new Uint8Array(readFileSync(input))));
  console.log(`fbx-to-ascii: wrote ${output}`);
}

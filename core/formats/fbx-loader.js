// FBX bytes -> three's FBXLoader scene (the first step of parseFBX in fbx.js and of ../rig/fbx-rig.js).
// Pure: runs in Node and in the browser alike (no DOM, no I/O, no globals touched).
//
// How FBXLoader is made to work here (fbx-header.js finds the bytes): textures go to a stub
// loader through the LoadingManager (no Image, no document); orthographic cameras are read
// as perspective ones (the loader sizes those from window.innerWidth); the loader's own Z-up
// turn is switched off (UpAxis read as Y) because it overwrites the root node's rotation, and
// the axes are applied here instead; Model names that repeat (two characters with the same
// bone names) are made unique, same length, in a copy of the bytes, because the loader binds
// animation tracks by node name. Names are restored from the file in the output.

import { FBXLoader } from 'three/addons/loaders/FBXLoader.js';
import { LoadingManager, PropertyBinding, Texture } from 'three';
import { FormatError } from './errors.js';

/** A plain Uint8Array view (a Node Buffer's slice() would share memory, not copy). */
export function toU8(bytes) {
  if (bytes instanceof ArrayBuffer) return new Uint8Array(bytes);
  if (ArrayBuffer.isView(bytes)) return new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  throw new TypeError('parseFBX expects an ArrayBuffer or a Uint8Array');
}

const NAME_POOL = 'abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789';

/** A copy of the bytes with the patches the loader needs; id -> original name for models. */
function prepareBytes(u8, header) {
  let out = null;
  const writable = () => (out ??= u8.slice());
  const { upAxis } = header.patches;
  if (upAxis && upAxis.value === 2) writeInt(writable(), upAxis, 1, header.format);
  // cameras are not joints; the loader sizes them from window.innerWidth: read them as Nulls
  for (const m of header.models) if (m.type === 'Camera' && m.typeAt >= 0) writable()[m.typeAt] = 0x58; // 'Xamera'

  if (header.format === 'ascii') unblockAsciiCheck(u8, writable);

  const sanitize = (s) => PropertyBinding.sanitizeNodeName(s);
  const taken = new Set(header.models.map((m) => sanitize(m.name)));
  const seen = new Set();
  for (const m of header.models) {
    const key = sanitize(m.name);
    if (!seen.has(key)) {
      seen.add(key);
      continue;
    }
    const bytes = writable();
    const variant = uniqueVariant(bytes, m, taken, sanitize);
    if (variant !== null) {
      taken.add(variant);
      seen.add(variant);
    }
  }
  // the loader wants an ArrayBuffer holding exactly the file (the caller's bytes are never written)
  if (out) return out.buffer;
  return u8.byteOffset === 0 && u8.byteLength === u8.buffer.byteLength ? u8.buffer : u8.slice().buffer;
}

/**
 * FBXLoader tells ASCII from binary by comparing the characters at offsets 0, 1, 3, 6, 10, ...
 * with 'Kaydara\\FBX\\Binary\\\\' and calls the file binary-looking ("Unknown format") on any
 * match, which an ordinary comment line can trigger. Blank such characters inside comments.
 */
function unblockAsciiCheck(u8, writable) {
  const magic = 'Kaydara\\FBX\\Binary\\\\';
  for (let i = 0, at = 0; i < magic.length && at < u8.length; at += ++i) {
    if (u8[at] !== magic.charCodeAt(i)) continue;
    let lineStart = at;
    while (lineStart > 0 && u8[lineStart - 1] !== 10) lineStart--;
    while (u8[lineStart] === 32 || u8[lineStart] === 9) lineStart++;
    if (u8[lineStart] === 59 && lineStart < at) writable()[at] = 32; // ';' comment
  }
}

function writeInt(bytes, where, value, format) {
  if (format === 'binary') new DataView(bytes.buffer, bytes.byteOffset).setInt32(where.at, value, true);
  else {
    // ASCII: same number of characters, padded with spaces the parser trims
    const text = String(value).padStart(where.length, ' ');
    for (let i = 0; i < where.length; i++) bytes[where.at + i] = text.charCodeAt(i);
  }
}

/** Rewrites one or two ASCII characters of a repeated name in place until it is unique. */
function uniqueVariant(bytes, model, taken, sanitize) {
  const { at, length } = model;
  const decode = () => new TextDecoder().decode(bytes.subarray(at, at + length));
  const positions = [];
  for (let i = length - 1; i >= 0; i--)
    if (/[A-Za-z0-9_]/.test(String.fromCharCode(bytes[at + i]))) positions.push(at + i);
  for (const p of positions) {
    const old = bytes[p];
    for (const ch of NAME_POOL) {
      bytes[p] = ch.charCodeAt(0);
      const name = sanitize(decode());
      if (!taken.has(name)) return name;
    }
    bytes[p] = old;
  }
  for (let a = 0; a < positions.length; a++) {
    for (let b = a + 1; b < positions.length; b++) {
      const oa = bytes[positions[a]],
        ob = bytes[positions[b]];
      for (const ca of NAME_POOL) {
        for (const cb of NAME_POOL) {
          bytes[positions[a]] = ca.charCodeAt(0);
          bytes[positions[b]] = cb.charCodeAt(0);
          const name = sanitize(decode());
          if (!taken.has(name)) return name;
        }
      }
      bytes[positions[a]] = oa;
      bytes[positions[b]] = ob;
    }
  }
  return null; // cannot happen for names of two or more letters; the tracks may then mix
}

/** A texture "loader" that never loads: the reader only wants the animation. */
function stubTextureLoader() {
  return {
    path: '',
    setPath(p) {
      this.path = p;
      return this;
    },
    setCrossOrigin() {
      return this;
    },
    load(url) {
      if (typeof url === 'string' && url.startsWith('blob:') && typeof URL.revokeObjectURL === 'function')
        URL.revokeObjectURL(url);
      return new Texture();
    },
  };
}

/** The file parsed by three's FBXLoader, made ready for it as above (also used by ../rig/fbx-rig.js). */
export function loadWithThree(u8, header, file) {
  if (header.format === 'ascii' && header.version < 7000) {
    throw new FormatError(`ASCII FBX version ${header.version} is not supported (7.0 or later is)`, { file });
  }
  if (header.format === 'binary' && header.version < 6100) {
    throw new FormatError(`binary FBX version ${header.version} is not supported (6.1 or later is)`, { file });
  }
  const buffer = prepareBytes(u8, header);
  const manager = new LoadingManager();
  manager.addHandler(/./, stubTextureLoader());
  try {
    return new FBXLoader(manager).parse(buffer, '');
  } catch (e) {
    // The loader's own messages are about its internals (DataView offsets, zlib): they stay out
    // of the message a user or the server's answer shows, and ride along as `cause` for a debugger.
    const err = new FormatError(
      'could not read the FBX: the file is damaged, or holds content the reader does not support',
      { file },
    );
    err.cause = e;
    throw err;
  }
}

// One entry point for the user's own character: bytes + file name -> Rig (README.md). Used by
// the browser, the CLI and the server alike. The format is told from the content (a renamed
// file still opens); the extension only words the error for bytes that are none of them.

import { isAsciiFBX, isBinaryFBX } from '../formats/fbx-header.js';
import { readBVHRig } from './bvh-rig.js';
import { readFBXRig } from './fbx-rig.js';
import { isGLB } from './gltf-container.js';
import { readGLTFRig } from './gltf-rig.js';
import { RIG_LIMITS, rigError } from './limits.js';

export { RIG_LIMITS } from './limits.js';

export const RIG_EXTENSIONS = ['glb', 'gltf', 'fbx', 'bvh'];

function toU8(bytes) {
  if (bytes instanceof ArrayBuffer) return new Uint8Array(bytes);
  if (ArrayBuffer.isView(bytes)) return new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  throw new TypeError('readRig expects an ArrayBuffer or a Uint8Array');
}

/** 'glb' | 'gltf' | 'fbx' | 'bvh' | null, from the first bytes. */
export function rigFormat(u8) {
  if (isGLB(u8)) return 'glb';
  if (isBinaryFBX(u8) || isAsciiFBX(u8)) return 'fbx';
  const head = new TextDecoder('latin1')
    .decode(u8.subarray(0, 256))
    .replace(/^\u00EF\u00BB\u00BF/, '')
    .trimStart();
  if (head.startsWith('HIERARCHY')) return 'bvh';
  if (head.startsWith('{')) return 'gltf';
  return null;
}

/**
 * readRig(bytes, { file, maxVertices }) -> Promise<Rig>. Throws (rejects with) a FormatError
 * whose .code says why: 'no-skeleton', 'too-many-vertices', 'too-many-joints', 'damaged',
 * 'unsupported'.
 */
export async function readRig(bytes, { file = '', maxVertices = RIG_LIMITS.maxVertices } = {}) {
  const u8 = toU8(bytes);
  const format = rigFormat(u8);
  const ext = file.toLowerCase().replace(/^.*\./, '');
  if (!format) {
    if (RIG_EXTENSIONS.includes(ext)) {
      throw rigError('damaged', `is not a readable .${ext} file (its first bytes are not ${ext.toUpperCase()})`, file);
    }
    throw rigError('unsupported', 'is not a character file (expected .glb, .gltf, .fbx or .bvh)', file);
  }
  let part;
  if (format === 'glb' || format === 'gltf') part = await readGLTFRig(u8, { file, maxVertices });
  else if (format === 'fbx') part = readFBXRig(u8, { file, maxVertices });
  else part = readBVHRig(u8, { file });
  return {
    name: file ? file.replace(/^.*[\\/]/, '').replace(/\.[^.]*$/, '') : 'character',
    source: { file, format },
    joints: part.joints,
    mesh: part.mesh,
    warnings: part.warnings,
  };
}

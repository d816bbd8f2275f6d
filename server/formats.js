// The clip formats the server accepts, by file extension, and how their bytes are served.
// The real check is the project's reader (core/formats/read-clip.js); this table only lets
// the server refuse an unknown type before reading the whole upload.
import path from 'node:path';
import { storedName } from './names.js';

export const CLIP_FORMATS = {
  bvh: { contentType: 'text/plain; charset=utf-8' }, // BVH is plain ASCII text
  fbx: { contentType: 'application/octet-stream' }, // FBX is binary (or ASCII); served as bytes
};

// A user's own character (a rig, issue #11) uploaded with `kind=rig`: the clip formats, whose
// rig need not move, and glTF (checked with core/rig/read-rig.js instead of the clip reader).
export const RIG_FORMATS = {
  ...CLIP_FORMATS,
  glb: { contentType: 'model/gltf-binary' },
  gltf: { contentType: 'model/gltf+json' },
};

/** 'bvh' | 'fbx' | null from a file name ('glb' | 'gltf' too for kind 'rig'). */
export function formatOfName(fileName, kind = 'clip') {
  const ext = path
    .extname(String(fileName || ''))
    .slice(1)
    .toLowerCase();
  return Object.hasOwn(kind === 'rig' ? RIG_FORMATS : CLIP_FORMATS, ext) ? ext : null;
}

export function contentTypeOf(format) {
  return (RIG_FORMATS[format] || { contentType: 'application/octet-stream' }).contentType;
}

/**
 * The name kept as metadata: the last path segment, control characters removed, at most 255
 * UTF-16 code units (the end kept, with the extension; never half a surrogate pair). Bidi
 * controls stay: names.js neutralises them where the name is shown. It is never used to build
 * a storage path (that is the sha256).
 */
export function cleanClipName(fileName) {
  const name = storedName(
    String(fileName || '')
      .split(/[\\/]/)
      .pop() || '',
    { keepEnd: true },
  ).trim();
  return name === '' || name === '.' || name === '..' ? 'clip' : name;
}

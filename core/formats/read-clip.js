// One entry point for every clip format: bytes + file name -> Scene. Used by the browser,
// the CLI and the server's upload validation, so a file that opens in one opens in all.

import { parseBVH } from './bvh.js';
import { FormatError, UnsupportedFormatError } from './errors.js';
import { makeScene } from '../scene/scene.js';
import { checkCharacter } from './limits.js';

const FBX_BINARY_MAGIC = 'Kaydara FBX Binary';

export function clipFormat(fileName) {
  const ext = fileName.toLowerCase().replace(/^.*\./, '');
  if (ext === 'bvh') return 'bvh';
  if (ext === 'fbx') return 'fbx';
  return null;
}

/**
 * readClipFile(bytes, fileName, options) -> Scene (one character per BVH; FBX may hold several).
 * options: keepRestFrame, unitMeters (BVH); take (FBX: index or name, first by default), fps;
 * maxFrames (the frame limit; default: this process's MAX_FRAMES setting, core/formats/limits.js).
 * An FBX scene also carries `takes` (all names) and `take` (the one read).
 * Every error is a FormatError (or UnsupportedFormatError) naming the file; every character
 * read is held to core/formats/limits.js.
 */
export async function readClipFile(bytes, fileName, options = {}) {
  let scene;
  try {
    scene = await readScene(bytes, fileName, options);
  } catch (e) {
    if (e instanceof FormatError || e instanceof UnsupportedFormatError) throw e;
    // a reader's own failure (a RangeError deep in a loader, say) still names the file
    throw new FormatError(`could not read the file (${e?.name ?? 'Error'}: ${e?.message ?? e})`, { file: fileName });
  }
  for (const c of scene.characters) checkCharacter(c, fileName, options);
  return scene;
}

async function readScene(bytes, fileName, options) {
  const format = clipFormat(fileName);
  if (!format) throw new UnsupportedFormatError(fileName);
  const u8 = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
  if (format === 'bvh') {
    if (u8.indexOf(0) !== -1)
      throw new FormatError('not a text BVH file (binary data found)', { file: fileName, line: 1 });
    return makeScene([parseBVH(u8, { ...options, file: fileName })]);
  }
  let parseFBX;
  try {
    ({ parseFBX } = await import('./fbx.js'));
  } catch (e) {
    throw new FormatError(`FBX support is not available (${e.message})`, { file: fileName });
  }
  const head = new TextDecoder('latin1').decode(u8.subarray(0, 32));
  if (
    !head.startsWith(FBX_BINARY_MAGIC) &&
    !/^\s*;|FBXHeaderExtension/.test(new TextDecoder('latin1').decode(u8.subarray(0, 2048)))
  ) {
    throw new FormatError('not an FBX file (no binary FBX header and no ASCII FBX header)', {
      file: fileName,
      line: 0,
    });
  }
  const result = parseFBX(u8, { ...options, file: fileName });
  const scene = makeScene(result.characters, { fps: result.fps });
  scene.takes = result.takes; // the file's animation stacks, for a chooser
  scene.take = result.take; // the one read
  return scene;
}

// Upload validation with the project's own format reader, the same one the browser and the CLI
// use (web/src/formats/read-clip.js), so a file the server accepts opens everywhere.

import { ApiError } from './errors.js';
import { storedName, shownName } from './names.js';

const READER_URL = new URL('../web/src/formats/read-clip.js', import.meta.url);

/** Loads readClipFile(bytes: Uint8Array, fileName: string) -> Scene. */
export async function loadClipReader() {
  const mod = await import(READER_URL.href);
  if (typeof mod.readClipFile !== 'function') {
    throw new Error(`${READER_URL.pathname} does not export readClipFile`);
  }
  return mod.readClipFile;
}

// fbx.js wraps whatever three.js's FBXLoader throws as "could not read the FBX (<its message>)",
// and for a damaged file that message is the JavaScript engine's or zlib's ("Offset is outside
// the bounds of the DataView", "invalid distance"): internals, not something a user can act on.
const WRAPPED_INTERNAL = /^could not read the FBX \(/;

/**
 * readClipFile for an upload: the reader's own FormatError and UnsupportedFormatError go to the
 * client as they are; anything else it throws (a wrapped loader error, an exception from
 * inside the reader) is logged and answered as a plain "damaged or truncated" 400.
 */
export async function readUpload(readClipFile, bytes, fileName, log) {
  try {
    return await readClipFile(bytes, fileName);
  } catch (err) {
    if (err?.name === 'UnsupportedFormatError') throw err;
    if (err?.name === 'FormatError' && !WRAPPED_INTERNAL.test(String(err.reason ?? ''))) throw err;
    log?.warn({ err, file: fileName }, 'the clip reader failed on an upload');
    const kind = String(fileName).toLowerCase().endsWith('.fbx') ? 'an FBX' : 'a BVH';
    throw new ApiError(400, 'malformed_file',
      `${shownName(fileName)}: could not be read as ${kind} file; it is damaged or truncated.`,
      { file: shownName(fileName), line: null });
  }
}

/** The metadata the server keeps about a clip, from the reader's Scene. */
export function summarizeScene(scene, fileName) {
  const characters = Array.isArray(scene?.characters) ? scene.characters : [];
  if (characters.length === 0) {
    throw new ApiError(400, 'malformed_file', `${shownName(fileName)}: the file holds no character.`, {
      file: shownName(fileName),
      line: null,
    });
  }
  const joints = characters.reduce(
    (n, c) => n + (Array.isArray(c.joints) ? c.joints.filter((j) => !j.isEndSite).length : 0),
    0,
  );
  const frames = Number(scene.frameCount ?? characters[0].frameCount ?? 0);
  const fps = Number(scene.fps ?? (characters[0].frameTime ? 1 / characters[0].frameTime : 0));
  return {
    characters: characters.map((c, i) => storedName(c.name ?? `character ${i + 1}`)),
    joints,
    frames: Number.isFinite(frames) ? Math.trunc(frames) : 0,
    fps: Number.isFinite(fps) ? fps : 0,
  };
}

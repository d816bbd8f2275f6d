// Upload validation with the project's own format reader, the same one the browser and the CLI
// use (core/formats/read-clip.js), so a file the server accepts opens everywhere. The
// server reads uploads in child processes (parse-pool.js, parse-child.js); this file holds
// what both sides share: loading the reader, the summary kept of a Scene, the error rules.

import { ApiError } from './errors.js';
import { storedName, shownName } from './names.js';
import { jointCount } from '../core/scene/scene.js';

const READER_URL = new URL('../core/formats/read-clip.js', import.meta.url);

/** Loads readClipFile(bytes: Uint8Array, fileName: string) -> Scene. */
export async function loadClipReader() {
  const mod = await import(READER_URL.href);
  if (typeof mod.readClipFile !== 'function') {
    throw new Error(`${READER_URL.pathname} does not export readClipFile`);
  }
  return mod.readClipFile;
}

const RIG_READER_URL = new URL('../core/rig/read-rig.js', import.meta.url);
let rigReader = null;

/** readRig(bytes, { file }) -> Rig, loaded on the first rig upload (it brings three's loaders). */
export async function readRigFile(bytes, fileName) {
  rigReader ??= (await import(RIG_READER_URL.href)).readRig;
  return rigReader(bytes, { file: fileName });
}

/** The metadata kept about a rig: its name and joints; no frames (a rig is a character, not a motion). */
export function summarizeRig(rig) {
  return {
    characters: [storedName(rig.name || 'character')],
    joints: jointCount(rig),
    frames: 0,
    fps: 0,
  };
}

// fbx.js wraps whatever three.js's FBXLoader throws as "could not read the FBX (<its message>)",
// and for a damaged file that message is the JavaScript engine's or zlib's ("Offset is outside
// the bounds of the DataView", "invalid distance"): internals, not something a user can act on.
const WRAPPED_INTERNAL = /^could not read the FBX \(/;

/**
 * Reads an upload with `summarize(bytes, fileName) -> summary` (the reader processes, or the
 * reader in this thread): the reader's own FormatError and UnsupportedFormatError go to the client as
 * they are, and so do the pool's ApiErrors (timeout, memory); anything else (a wrapped loader
 * error, an exception inside the reader) is logged and answered as a "damaged or truncated" 400.
 */
export async function readUpload(summarize, bytes, fileName, log, kind = 'clip') {
  let summary;
  try {
    summary = await summarize(bytes, fileName, kind);
  } catch (err) {
    if (err instanceof ApiError || err?.name === 'UnsupportedFormatError') throw err;
    if (err?.name === 'FormatError' && !WRAPPED_INTERNAL.test(String(err.reason ?? ''))) throw err;
    log?.warn({ err, file: fileName }, 'the clip reader failed on an upload');
    const kind = String(fileName).toLowerCase().endsWith('.fbx') ? 'an FBX' : 'a BVH';
    throw new ApiError(
      400,
      'malformed_file',
      `${shownName(fileName)}: could not be read as ${kind} file; it is damaged or truncated.`,
      { file: shownName(fileName), line: null },
    );
  }
  if (summary.characters.length === 0) {
    throw new ApiError(400, 'malformed_file', `${shownName(fileName)}: the file holds no character.`, {
      file: shownName(fileName),
      line: null,
    });
  }
  return summary;
}

/**
 * summarize() for readUpload with a reader run in this thread (tests that replace the reader);
 * rigs as the children do.
 */
export const inThread =
  (readClipFile, options = {}) =>
  async (bytes, fileName, kind = 'clip') =>
    kind === 'rig'
      ? summarizeRig(await readRigFile(bytes, fileName))
      : sceneSummary(await readClipFile(bytes, fileName, options));

/** The metadata the server keeps about a clip, from the reader's Scene (no character: []). */
export function sceneSummary(scene) {
  const characters = Array.isArray(scene?.characters) ? scene.characters : [];
  const joints = characters.reduce((n, c) => n + (Array.isArray(c.joints) ? jointCount(c) : 0), 0);
  const frames = Number(scene?.frameCount ?? characters[0]?.frameCount ?? 0);
  const fps = Number(scene?.fps ?? (characters[0]?.frameTime ? 1 / characters[0].frameTime : 0));
  return {
    characters: characters.map((c, i) => storedName(c.name ?? `character ${i + 1}`)),
    joints,
    frames: Number.isFinite(frames) ? Math.trunc(frames) : 0,
    fps: Number.isFinite(fps) ? fps : 0,
  };
}

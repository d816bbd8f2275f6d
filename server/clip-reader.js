// Upload validation with the project's own format reader, the same one the browser and the CLI
// use (core/formats/read-clip.js), so a file the server accepts opens everywhere.

import { ApiError } from './errors.js';
import { storedName, shownName } from './names.js';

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
    joints: rig.joints.filter((j) => !j.isEndSite).length,
    frames: 0,
    fps: 0,
  };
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

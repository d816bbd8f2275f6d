// Reads corpus files in a worker thread, so a hang or a memory blow-up of one case is caught
// (the test ends the worker) instead of stopping the suite. Reads with readClipFile, the
// function the browser, the CLI and the server call, and checks what it returns.
import fs from 'node:fs';
import { parentPort } from 'node:worker_threads';
import { readClipFile } from '../../core/formats/read-clip.js';
import { FormatError, UnsupportedFormatError } from '../../core/formats/errors.js';
import { LIMITS } from '../../core/formats/limits.js';
import { characterPositionsMeters } from '../../core/scene/fk.js';

/** What is wrong with a scene the reader accepted, or null. */
function problem(scene) {
  if (!scene.characters.length) return 'no characters';
  if (!(scene.fps >= 1 / LIMITS.maxFrameTime && scene.fps <= 1 / LIMITS.minFrameTime)) return `fps ${scene.fps}`;
  if (!(scene.frameCount >= 1)) return `frameCount ${scene.frameCount}`;
  for (const c of scene.characters) {
    if (c.motion.length !== c.frameCount * c.channelCount) return `${c.name}: motion length`;
    for (const v of c.motion) if (!(Math.abs(v) <= LIMITS.maxAbsValue)) return `${c.name}: channel value ${v}`;
    for (const j of c.joints) if (!j.offset.every(Number.isFinite)) return `${c.name}: offset of ${j.name}`;
    if (!(c.unitMeters > 0)) return `${c.name}: unitMeters ${c.unitMeters}`;
    for (const v of characterPositionsMeters(c)) if (!Number.isFinite(v)) return `${c.name}: world position ${v}`;
  }
  return null;
}

parentPort.on('message', async ({ path, name }) => {
  let out;
  try {
    const scene = await readClipFile(fs.readFileSync(path), name);
    out = { kind: 'ok', frames: scene.frameCount, characters: scene.characters.length, problem: problem(scene) };
  } catch (e) {
    out = {
      kind: 'error',
      name: e?.name,
      formatError: e instanceof FormatError || e instanceof UnsupportedFormatError,
      file: e?.file,
      line: e?.line,
      reason: e?.reason ?? null,
      message: String(e?.message ?? e),
    };
  }
  parentPort.postMessage(out);
});

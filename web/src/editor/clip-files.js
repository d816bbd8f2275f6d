// Files the user opened -> scene characters, and one message per bad file. Reading never
// throws: loadClipFiles returns { characters, files, errors, problems, truncated }, so the
// caller can open the good files of a pair and keep its scene when none is good. No React here.
import { readClipFile } from '../../../core/formats/read-clip.js';
import { errorWords } from '../model/error-words.js';
import { serverLimits } from '../../../core/share/share-api.js';
import { uniqueCharacterNames } from '../../../core/scene/scene.js';

/** Reads a clip on this thread: the reader's signature (the solver worker's readClip has it too). */
async function readHere(bytes, name, { onProgress, ...options } = {}) {
  return { scene: await readClipFile(bytes, name, { ...options, onProgress }), bytes };
}

/**
 * files: File[] (or { name, arrayBuffer() }), { takes: { [fileName]: take index or name },
 * intact: { [fileName]: frames } (open only that many frames of a cut-off BVH),
 * read: (bytes, name, { onProgress, ...options }) -> { scene, bytes } (default: on this thread;
 * the editor passes the solver worker's, so a 50 MB BVH never freezes the page),
 * onProgress: (fraction of all the files read), limits: { maxFrames? } (default: the server's,
 * GET /api/limits) } ->
 * { characters, files: [{ name, bytes }], errors: string[] (plain words, then the reader's
 * line), problems: [{ file, plain, detail }], truncated: [{ file, intactFrames, frames }],
 * takeInfo: [{ file, takes, take }] } (takeInfo: the FBX files with more than one take).
 */
export async function loadClipFiles(files, { takes = {}, intact = {}, read = readHere, onProgress, limits } = {}) {
  const { maxFrames } = limits ?? (await serverLimits());
  const characters = [];
  const kept = [];
  const problems = [];
  const truncated = [];
  const takeInfo = [];
  for (const [i, file] of files.entries()) {
    try {
      const options = takes[file.name] === undefined ? {} : { take: takes[file.name] };
      if (intact[file.name]) options.intactFrames = intact[file.name];
      if (maxFrames) options.maxFrames = maxFrames;
      if (onProgress) options.onProgress = (f) => onProgress((i + f) / files.length);
      const { scene, bytes } = await read(new Uint8Array(await file.arrayBuffer()), file.name, options);
      for (const c of scene.characters) characters.push(c);
      kept.push({ name: file.name, bytes });
      if (scene.takes?.length > 1) takeInfo.push({ file: file.name, takes: scene.takes, take: scene.take });
    } catch (e) {
      const { plain, detail } = errorWords(e, file.name);
      const named = detail.includes(file.name) ? detail : `${file.name}: ${detail}`;
      problems.push({ file: file.name, plain, detail: named });
      if (e?.truncated === true && e.intactFrames > 1) {
        // TruncatedMotionError
        truncated.push({ file: file.name, intactFrames: e.intactFrames, frames: e.frames });
      }
    }
  }
  if (!problems.length && !characters.length) problems.push({ file: '', plain: 'No clips to open.', detail: '' });
  uniqueCharacterNames(characters);
  const errors = problems.map((p) => (p.detail ? `${p.plain}\n${p.detail}` : p.plain));
  return { characters, files: kept, errors, problems, truncated, takeInfo };
}

// Files the user opened -> scene characters, or a message per bad file. Reading never throws:
// loadClipFiles returns { characters, files, errors }, errors naming the file and the problem,
// so the caller can keep its current scene when anything is wrong. No React here.
import { readClipFile } from '../../../core/formats/read-clip.js';

/**
 * files: File[] (or { name, arrayBuffer() }), { takes: { [fileName]: take index or name } } ->
 * { characters, files: [{ name, bytes }], errors: string[], takeInfo: [{ file, takes, take }] }
 * (takeInfo lists the FBX files that hold more than one take, with the one read).
 */
export async function loadClipFiles(files, { takes = {} } = {}) {
  const characters = [];
  const kept = [];
  const errors = [];
  const takeInfo = [];
  for (const file of files) {
    try {
      const bytes = new Uint8Array(await file.arrayBuffer());
      const scene = await readClipFile(bytes, file.name, takes[file.name] === undefined ? {} : { take: takes[file.name] });
      for (const c of scene.characters) characters.push(c);
      kept.push({ name: file.name, bytes });
      if (scene.takes?.length > 1) takeInfo.push({ file: file.name, takes: scene.takes, take: scene.take });
    } catch (e) {
      const msg = e?.message ?? String(e);
      errors.push(msg.includes(file.name) ? msg : `${file.name}: ${msg}`);
    }
  }
  if (!errors.length && !characters.length) errors.push('no clips to open');
  // unique names
  const names = new Set();
  for (const c of characters) {
    let n = c.name, k = 2;
    while (names.has(n)) n = `${c.name}-${k++}`;
    c.name = n;
    names.add(n);
  }
  return { characters, files: kept, errors, takeInfo };
}

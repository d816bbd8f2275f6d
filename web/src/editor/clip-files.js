// Files the user opened -> scene characters, or a message per bad file. Reading never throws:
// loadClipFiles returns { characters, files, errors }, errors naming the file and the problem,
// so the caller can keep its current scene when anything is wrong. No React here.
import { readClipFile } from '../formats/read-clip.js';

/** files: File[] (or { name, arrayBuffer() }) -> { characters, files: [{ name, bytes }], errors: string[] } */
export async function loadClipFiles(files) {
  const characters = [];
  const kept = [];
  const errors = [];
  for (const file of files) {
    try {
      const bytes = new Uint8Array(await file.arrayBuffer());
      const scene = await readClipFile(bytes, file.name);
      for (const c of scene.characters) characters.push(c);
      kept.push({ name: file.name, bytes });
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
  return { characters, files: kept, errors };
}

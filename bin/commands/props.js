// --prop FILE[:fixed|moving][:scale=C]: the props of a retarget, read with core/formats/prop-file.js.
import fs from 'node:fs';
import path from 'node:path';
import { readPropFile } from '../../core/formats/prop-file.js';
import { FileError } from './errors.js';
import { characterIndex } from './rig-targets.js';

/** parseProps(values, scene) -> Prop[]: each --prop value read, its kind and scale applied. */
export function parseProps(values = [], scene) {
  const names = new Set(scene.characters.map((c) => c.name));
  return values.map((value) => {
    const [file, ...options] = value.split(':');
    let kind = null,
      scaleWith = null;
    for (const opt of options) {
      if (opt === 'fixed' || opt === 'moving') kind = opt;
      else if (opt.startsWith('scale=')) scaleWith = characterIndex(opt.slice(6), scene.characters, '--prop scale');
      else throw new Error(`--prop ${value}: unknown option '${opt}' (fixed, moving, scale=C)`);
    }
    let bytes;
    try {
      bytes = fs.readFileSync(file);
    } catch (e) {
      throw new FileError(file, `cannot read: ${e.code === 'ENOENT' ? 'no such file' : e.message}`);
    }
    let prop;
    try {
      prop = readPropFile(bytes, path.basename(file), { fps: scene.fps, unitMeters: scene.characters[0].unitMeters });
    } catch (e) {
      throw new FileError(file, e.reason ?? e.message);
    }
    if (kind) prop.kind = kind;
    if (scaleWith !== null && prop.kind === 'fixed') throw new Error(`--prop ${value}: a fixed prop does not scale`);
    prop.scaleWith = scaleWith;
    let n = prop.name,
      k = 2;
    while (names.has(n)) n = `${prop.name}-${k++}`;
    names.add(n);
    return { ...prop, name: n, source: { ...prop.source, path: file } };
  });
}

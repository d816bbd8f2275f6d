// The retargeted result -> one BVH per character (rotations fitted to the scaled skeleton).
import { retargetedCharacters } from '../../../core/solver/export-motion.js';
import { writeBVH } from '../../../core/formats/bvh.js';
import { download, exportName } from './download.js';

/** retargetedScene(scene, input, positions, doc) -> { characters (named as in the document), maxDeviationM, jointTracks } */
export function retargetedScene(scene, input, positions, doc) {
  const out = retargetedCharacters(scene, input, positions, {
    scale: doc.characters.map((c) => c.scale),
    segmentScale: doc.characters.map((c) => ({ ...c.segmentScale })),
  });
  out.characters.forEach((c, i) => {
    c.name = doc.characters[i]?.name ?? c.name;
  });
  return out;
}

/** Downloads <name>_retargeted.bvh for every character; returns the file names. */
export async function exportBVH(retargeted) {
  const names = [];
  const taken = new Set();
  for (const c of retargeted.characters) {
    const name = exportName(c.name, 'bvh', taken);
    download(name, writeBVH(c, { includeRestFrame: false }), 'text/plain');
    names.push(name);
    await new Promise((r) => setTimeout(r, 150)); // one download at a time
  }
  return names;
}

// The retargeted result -> one BVH per character (rotations fitted to the scaled skeleton), on
// this thread or in the solver worker.
import { retargetedCharacters } from '../../../core/solver/export-motion.js';
import { writeBVH } from '../../../core/formats/bvh.js';
import { download, exportName } from './download.js';

/**
 * retargetedScene(scene, input, positions, doc)
 *   -> { characters (named as in the document), maxDeviationM, jointTracks }
 */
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

/**
 * The characters kept[c] of the solved take as BVH files, fitted and written in the solver
 * worker (retargetBVH: solver-client.js; a long take's fit takes minutes and would freeze the
 * page), downloaded as <name>_retargeted.bvh; onProgress(fraction). Returns the file names.
 */
export async function exportBVHInWorker(retargetBVH, { scene, input, positions, doc, kept }, { onProgress } = {}) {
  const pick = (list) => list.filter((_, c) => kept[c]);
  const blobs = await retargetBVH(
    {
      scene: { ...scene, characters: pick(scene.characters) },
      input: { ...input, vertexInfo: { jointToVertex: pick(input.vertexInfo.jointToVertex) } },
      positions,
      scale: pick(doc.characters.map((c) => c.scale)),
      segmentScale: pick(doc.characters.map((c) => ({ ...c.segmentScale }))),
    },
    { onProgress },
  );
  const names = pick(doc.characters.map((c, i) => c.name ?? scene.characters[i].name));
  const taken = new Set();
  const written = [];
  for (const [i, blob] of blobs.entries()) {
    const name = exportName(names[i], 'bvh', taken);
    download(name, blob);
    written.push(name);
    await new Promise((r) => setTimeout(r, 150)); // one download at a time
  }
  return written;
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

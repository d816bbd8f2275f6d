// Duet - the glTF export worker (issue 14): the rotation fit of the solved take and three's
// GLTFExporter off the page's thread, so a long take's "Export glTF" never freezes the editor.
// Started for one export by gltf-export-client.js and ended after it. SPDX-License-Identifier: GPL-3.0-or-later
//
// GLTFExporter needs no DOM for this scene: the capsules have plain colours (no textures, so no
// canvas), and it packs the binary with Blob and FileReader, which workers have.
//   in:  { scene, input, positions, scale, segmentScale, names, props, propFrameTime, title }
//        (scene: { fps, frameCount, characters }; input: what the fit reads, as retargetBVH's)
//   out: { type: 'progress', fraction } ..., then { type: 'done', glb: ArrayBuffer } (transferred)
//        or { type: 'error', message }
import { retargetedCharacters } from '../../../core/solver/export-motion.js';
import { sceneToGLB } from './export-gltf.js';

const FIT_SHARE = 0.9; // of the progress: the rotation fit (the rest: building and packing the glTF)

self.onmessage = async ({ data: job }) => {
  const progress = (fraction) => self.postMessage({ type: 'progress', fraction });
  try {
    const { scene, input, positions, scale, segmentScale, names, props, propFrameTime, title } = job;
    const fit = retargetedCharacters(scene, input, positions, {
      scale,
      segmentScale,
      onProgress: (f) => progress(FIT_SHARE * f),
    });
    fit.characters.forEach((c, i) => {
      c.name = names[i] ?? c.name;
    });
    progress(FIT_SHARE);
    const glb = await sceneToGLB(
      { characters: fit.characters, jointTracks: fit.jointTracks, props, propFrameTime },
      title,
    );
    progress(1);
    self.postMessage({ type: 'done', glb }, [glb]);
  } catch (e) {
    self.postMessage({ type: 'error', message: (e && e.message) || String(e) });
  }
};

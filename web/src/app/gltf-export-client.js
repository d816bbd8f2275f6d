// "Export glTF" of the solved take in its own worker (gltf.worker.js): the rotation fit and the
// .glb made off the page's thread with progress, then downloaded here. The worker lives for one
// export. No React here.
import { download, exportName, sceneStem } from './download.js';

/** job -> ArrayBuffer (.glb); onProgress(fraction). Rejects with the worker's message. */
export function glbInWorker(job, { onProgress } = {}) {
  const worker = new Worker(new URL('./gltf.worker.js', import.meta.url), { type: 'module', name: 'duet-gltf' });
  return new Promise((resolve, reject) => {
    worker.onmessage = ({ data }) => {
      if (data.type === 'progress') onProgress?.(data.fraction);
      else if (data.type === 'done') resolve(data.glb);
      else reject(new Error(data.message));
    };
    worker.onerror = (e) => reject(new Error(e.message || 'the glTF export worker failed'));
    worker.postMessage(job);
  }).finally(() => worker.terminate());
}

/**
 * The characters kept[c] of the solved take (and the props) as <scene>_retargeted.glb, fitted
 * and written in the worker. Returns the file name.
 */
export async function exportGLTFInWorker({ scene, input, positions, doc, kept, props, title }, { onProgress } = {}) {
  const pick = (list) => list.filter((_, c) => kept[c]);
  const stem = sceneStem(title || 'duet-scene');
  const glb = await glbInWorker(
    {
      scene: { fps: scene.fps, frameCount: scene.frameCount, characters: pick(scene.characters) },
      input: {
        frameMap: input.frameMap,
        vertices: input.vertices,
        positions: input.positions,
        vertexInfo: { jointToVertex: pick(input.vertexInfo.jointToVertex) },
      },
      positions,
      scale: pick(doc.characters.map((c) => c.scale)),
      segmentScale: pick(doc.characters.map((c) => ({ ...c.segmentScale }))),
      names: pick(doc.characters.map((c, i) => c.name ?? scene.characters[i].name)),
      props,
      propFrameTime: scene.characters[0].frameTime,
      title: stem,
    },
    { onProgress },
  );
  const name = exportName(stem, 'glb');
  download(name, glb, 'model/gltf-binary');
  return name;
}

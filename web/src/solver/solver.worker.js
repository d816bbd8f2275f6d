// Duet - the solver worker: a dedicated Web Worker that owns the engine's WASM module
// (pthreads: the module's own pthread pool lives in nested workers) and answers typed
// messages. SPDX-License-Identifier: GPL-3.0-or-later
//
// Started by solver-client.js as
//   new Worker(new URL('./solver.worker.js', import.meta.url), { type: 'module' })
// (Vite bundles it; the WASM files themselves are loaded at run time from /wasm/, which
// Vite serves from public/). The page must be cross-origin isolated.
//
// Messages in (page -> worker) and out (worker -> page):
//   { type: 'init', options? }            -> { type: 'ready', threads, poolSize, crossOriginIsolated, version }
//        options: { scriptUrl?, wasmUrl?, poolSize? } for loadDuetModule (wasm-module.js).
//        Sent once; any other request before it initialises with default options.
//   { type: 'meshEdges', id, positions }  -> { type: 'meshEdges', id, edges }
//        positions: Float64Array (x,y,z per vertex, metres); edges: Uint32Array of i<j pairs
//        (interaction mesh, Delaunay tetrahedralization), transferred.
//   { type: 'supportPolygon', id, points } -> { type: 'supportPolygon', id, polygon }
//        points: Float64Array (x,z ground-plane pairs); polygon: Float64Array CCW hull points.
//   any failure                            -> { type: 'error', id, message }
//        (id is null for an initialisation failure that no request caused).
//   { type: 'readClip', id, bytes: Uint8Array, name, options? } -> { type: 'readClip', id, scene, bytes }
//        a clip file read off the page's thread (core/formats/read-clip.js), with
//        { type: 'progress', id, fraction } on the way (BVH: as the motion is read); the bytes
//        come back (transferred both ways: a 50 MB file is never held twice); the motions come in
//        shared memory where the page is cross-origin isolated (shared-arrays.js: any worker the page
//        hands the scene to then reads them without a copy on the page's thread), else transferred.
//        A reader's error keeps its fields (file, line, truncated, intactFrames, frames) in `fields`.
//   { type: 'writeBVH', id, character, options? } -> { type: 'writeBVH', id, blob: Blob }
//        BVH text made in pieces into a Blob (never one string), with progress as above
//   { type: 'retargetBVH', id, scene, input, positions, scale, segmentScale } -> { blobs: Blob[] }
//        the solved take as one BVH per character (core/solver/export-motion.js, then writeBVH's
//        pieces): the rotation fit of a long take takes minutes, so it runs here, with progress.
//        scene: { fps, frameCount, characters }, input: { frameMap, vertices, positions,
//        vertexInfo: { jointToVertex } } (plain parts: what the fit reads).
//   setScene / solve / playhead / cancel and the streamed solveEvent messages: solve-session.js.
// Handlers for further request types register in `handlers`:
// handler(module, msg) -> { reply, transfer? } or a promise of it.
import {
  disposeDuetModule,
  duetThreads,
  interactionMeshEdges,
  loadDuetModule,
  supportPolygon,
} from '../../../core/solver/wasm-module.js';
import { createSolveSession } from '../../../core/solver/solve-session.js';
import { readClipFile } from '../../../core/formats/read-clip.js';
import { bvhChunks } from '../../../core/formats/bvh.js';
import { retargetedCharacters } from '../../../core/solver/export-motion.js';
import { shareMotions } from './shared-arrays.js';

let modulePromise = null;
const NO_MODULE = new Set(['readClip', 'writeBVH', 'retargetBVH']); // file work that needs no engine
const FIT_SHARE = 0.85; // of a retarget export's progress: the rotation fit (the rest: the text)
const ERROR_FIELDS = ['name', 'file', 'line', 'truncated', 'intactFrames', 'frames'];

/** The buffers of a read scene's motions, to transfer (each character owns its own; shared ones are not moved). */
function motionBuffers(scene) {
  const out = new Set();
  for (const c of scene.characters ?? [])
    if (ArrayBuffer.isView(c.motion) && c.motion.buffer instanceof ArrayBuffer) out.add(c.motion.buffer);
  return [...out];
}

/** A character's BVH as a Blob of pieces; onFrames(done, total). */
function bvhBlob(character, options, onFrames) {
  return new Blob(Array.from(bvhChunks(character, { ...options, onFrames })), { type: 'text/plain' });
}

function init(options = {}) {
  if (!modulePromise) modulePromise = loadDuetModule(options);
  return modulePromise;
}

export const handlers = {
  meshEdges(module, msg) {
    const edges = interactionMeshEdges(module, msg.positions);
    return { reply: { edges }, transfer: [edges.buffer] };
  },
  supportPolygon(module, msg) {
    const polygon = supportPolygon(module, msg.points);
    return { reply: { polygon }, transfer: [polygon.buffer] };
  },
  async readClip(module, msg) {
    const onProgress = (fraction) => self.postMessage({ type: 'progress', id: msg.id, fraction });
    const scene = shareMotions(await readClipFile(msg.bytes, msg.name, { ...(msg.options || {}), onProgress }));
    onProgress(1);
    return { reply: { scene, bytes: msg.bytes }, transfer: [msg.bytes.buffer, ...motionBuffers(scene)] };
  },
  writeBVH(module, msg) {
    const onFrames = (done, total) => self.postMessage({ type: 'progress', id: msg.id, fraction: done / total });
    return { reply: { blob: bvhBlob(msg.character, msg.options || {}, onFrames) } };
  },
  retargetBVH(module, msg) {
    const progress = (fraction) => self.postMessage({ type: 'progress', id: msg.id, fraction });
    const { scene, input, positions, scale, segmentScale } = msg;
    const fit = retargetedCharacters(scene, input, positions, {
      scale,
      segmentScale,
      onProgress: (f) => progress(FIT_SHARE * f),
    });
    const n = fit.characters.length;
    const blobs = fit.characters.map((c, i) =>
      bvhBlob(c, { includeRestFrame: false }, (done, total) =>
        progress(FIT_SHARE + ((1 - FIT_SHARE) * (i + done / total)) / n),
      ),
    );
    return { reply: { blobs, maxDeviationM: fit.maxDeviationM } };
  },
  // setScene, solve, playhead, cancel: on-the-fly retargeting (solve-session.js)
  ...createSolveSession((msg, transfer) => self.postMessage(msg, transfer)),
};

async function onMessage(msg) {
  const id = msg.id ?? null;
  try {
    if (msg.type === 'init') {
      const module = await init(msg.options);
      self.postMessage({
        type: 'ready',
        threads: duetThreads(module),
        poolSize: module.duetPoolSize,
        crossOriginIsolated: Boolean(self.crossOriginIsolated),
        version: module.duetVersion,
      });
      return;
    }
    if (msg.type === 'dispose') {
      if (modulePromise) disposeDuetModule(await modulePromise);
      modulePromise = null;
      self.postMessage({ type: 'disposed', id });
      return;
    }
    const handler = handlers[msg.type];
    if (!handler) throw new Error(`unknown request type ${JSON.stringify(msg.type)}`);
    const module = NO_MODULE.has(msg.type) ? null : await init();
    const { reply, transfer = [] } = await handler(module, msg);
    self.postMessage({ ...reply, type: msg.type, id }, transfer);
  } catch (e) {
    const fields = {};
    for (const k of ERROR_FIELDS) if (e && typeof e[k] !== 'object' && e[k] !== undefined) fields[k] = e[k];
    self.postMessage({ type: 'error', id, message: (e && e.message) || String(e), fields });
  }
}

self.onmessage = (e) => {
  onMessage(e.data || {});
};

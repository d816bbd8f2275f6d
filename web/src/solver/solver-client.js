// Duet - the page's handle on the solver worker. SPDX-License-Identifier: GPL-3.0-or-later
//
//   const solver = createSolverClient();
//   const { threads, version } = await solver.ready;   // rejects if the module cannot load
//   const edges = await solver.meshEdges(positions);   // Float64Array -> Uint32Array (i<j pairs)
//   const poly = await solver.supportPolygon(xz);      // Float64Array -> Float64Array (CCW)
//   solver.dispose();
//
//   const { scene, bytes } = await solver.readClip(bytes, 'take.bvh', { onProgress });  // off the page's thread
//   const blob = await solver.writeBVH(character, { onProgress });          // BVH in pieces
//   const blobs = await solver.retargetBVH({ scene, input, positions, scale, segmentScale }, { onProgress })
// Also: solver.request(type, fields, transfer, onProgress?) for request types added to solver.worker.js,
// and solver.worker (the Worker). See solver.worker.js for the message protocol.
// options: { worker? (an existing Worker, for tests), scriptUrl?, wasmUrl?, poolSize? }.

export function createSolverClient(options = {}) {
  const worker =
    options.worker ||
    new Worker(new URL('./solver.worker.js', import.meta.url), { type: 'module', name: 'duet-solver' });
  let nextId = 1;
  let disposed = false;
  const pending = new Map();
  let readyResolve, readyReject;
  const ready = new Promise((resolve, reject) => {
    readyResolve = resolve;
    readyReject = reject;
  });
  ready.catch(() => {}); // an unobserved failure is reported through every request anyway

  function failAll(err) {
    readyReject(err);
    for (const { reject } of pending.values()) reject(err);
    pending.clear();
  }

  const solveListeners = new Set();
  worker.onmessage = (e) => {
    const msg = e.data || {};
    if (msg.type === 'solveEvent') {
      for (const cb of solveListeners) cb(msg);
      return;
    }
    if (msg.type === 'ready') {
      readyResolve({
        threads: msg.threads,
        version: msg.version,
        poolSize: msg.poolSize,
        crossOriginIsolated: msg.crossOriginIsolated,
      });
      return;
    }
    if (msg.type === 'error' && (msg.id === null || msg.id === undefined)) {
      failAll(new Error(msg.message));
      return;
    }
    const p = pending.get(msg.id);
    if (!p) return;
    if (msg.type === 'progress') {
      p.onProgress?.(msg.fraction);
      return;
    }
    pending.delete(msg.id);
    // a reader's error keeps what the message bar reads (file, line, a cut-off file's frames)
    if (msg.type === 'error') p.reject(Object.assign(new Error(msg.message), msg.fields || {}));
    else p.resolve(msg);
  };
  worker.onerror = (e) => {
    if (e && typeof e.preventDefault === 'function') e.preventDefault();
    failAll(new Error(`solver worker failed: ${(e && e.message) || 'could not start'}`));
  };

  const { worker: _w, ...initOptions } = options;
  worker.postMessage({ type: 'init', options: initOptions });

  function request(type, fields = {}, transfer = [], onProgress = null) {
    if (disposed) return Promise.reject(new Error('solver client disposed'));
    const id = nextId++;
    return new Promise((resolve, reject) => {
      pending.set(id, { resolve, reject, onProgress });
      worker.postMessage({ ...fields, type, id }, transfer);
    });
  }

  return {
    ready,
    worker,
    request,
    /** Streamed retargeting events (see solve-session.js); returns an unsubscribe function. */
    onSolveEvent(cb) {
      solveListeners.add(cb);
      return () => solveListeners.delete(cb);
    },
    async meshEdges(positions) {
      const copy = Float64Array.from(positions); // transferred: the caller keeps its array
      const msg = await request('meshEdges', { positions: copy }, [copy.buffer]);
      return msg.edges;
    },
    async supportPolygon(points) {
      const copy = Float64Array.from(points);
      const msg = await request('supportPolygon', { points: copy }, [copy.buffer]);
      return msg.polygon;
    },
    /**
     * A clip file read in the worker: bytes (transferred there and back) -> { scene, bytes };
     * onProgress(fraction). Rejects with the reader's error fields (file, line, truncated, ...).
     */
    async readClip(bytes, name, { onProgress, ...options } = {}) {
      const msg = await request('readClip', { bytes, name, options }, [bytes.buffer], onProgress);
      return { scene: msg.scene, bytes: msg.bytes };
    },
    /** A character's BVH made in the worker, in pieces: -> Blob; onProgress(fraction). */
    async writeBVH(character, { onProgress, ...options } = {}) {
      return (await request('writeBVH', { character, options }, [], onProgress)).blob;
    },
    /**
     * The solved take as one BVH Blob per character, fitted and written in the worker.
     * job: { scene, input, positions, scale, segmentScale } (copied: the caller keeps its own).
     */
    async retargetBVH({ scene, input, positions, scale, segmentScale }, { onProgress } = {}) {
      const fields = {
        scene: { fps: scene.fps, frameCount: scene.frameCount, characters: scene.characters },
        input: {
          frameMap: input.frameMap,
          vertices: input.vertices,
          positions: input.positions,
          vertexInfo: { jointToVertex: input.vertexInfo.jointToVertex },
        },
        positions,
        scale,
        segmentScale,
      };
      return (await request('retargetBVH', fields, [], onProgress)).blobs;
    },
    dispose() {
      if (disposed) return;
      disposed = true;
      failAll(new Error('solver client disposed'));
      worker.terminate();
    },
  };
}

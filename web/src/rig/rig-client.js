// The page's handle on the rig worker (rig.worker.js has the protocol). One worker per page,
// started on first use; requests are answered in any order, by id.
//   const rc = getRigClient();
//   const { rig, mapping, mapError } = await rc.read(key, bytes, file, source);
//   const motion = await rc.motion(key, { character, targetToSource, ... }, { onProgress });

let shared = null;

export function createRigClient() {
  const worker = new Worker(new URL('./rig.worker.js', import.meta.url), { type: 'module', name: 'duet-rig' });
  let nextId = 1;
  const pending = new Map();
  worker.onmessage = (e) => {
    const msg = e.data || {};
    const p = pending.get(msg.id);
    if (!p) return;
    if (msg.type === 'progress') {
      p.onProgress?.(msg.fraction);
      return;
    }
    pending.delete(msg.id);
    if (msg.ok) p.resolve(msg);
    else p.reject(Object.assign(new Error(msg.error), { code: msg.code }));
  };
  worker.onerror = (e) => {
    e?.preventDefault?.();
    const err = new Error(`the character reader failed: ${e?.message || 'could not start'}`);
    for (const p of pending.values()) p.reject(err);
    pending.clear();
  };
  const request = (type, fields, transfer = [], onProgress) =>
    new Promise((resolve, reject) => {
      const id = nextId++;
      pending.set(id, { resolve, reject, onProgress });
      worker.postMessage({ type, id, ...fields }, transfer);
    });
  return {
    read: (key, bytes, file, source) => request('read', { key, bytes, file, source }),
    motion: (key, fields, { onProgress } = {}) => request('motion', { key, ...fields }, [], onProgress),
    drop: (key) => worker.postMessage({ type: 'drop', key }),
    dispose: () => worker.terminate(),
  };
}

export function getRigClient() {
  shared ??= createRigClient();
  return shared;
}

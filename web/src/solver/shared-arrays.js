// Long takes' big arrays in shared memory (issue 14): a typed array on a SharedArrayBuffer crosses
// postMessage without a copy, so the page hands a 10-minute take's motions (2 x 55 MB) and its
// solver input (24 MB) to a worker with no work on its own thread; a copy of that size costs it
// hundreds of milliseconds on a busy machine. The arrays are never written after they are made.
// Only where the page is cross-origin isolated (the threaded solver needs it anyway); elsewhere
// the arrays stay as they are (copied or transferred as before). No React here.

/** Can shared arrays cross to the page and its workers here? */
export const canShare = () => typeof SharedArrayBuffer !== 'undefined' && globalThis.crossOriginIsolated === true;

/** The same values in a typed array of the same kind on shared memory (as it is when it cannot share). */
export function shared(array) {
  if (!canShare() || !ArrayBuffer.isView(array) || array.buffer instanceof SharedArrayBuffer) return array;
  const out = new array.constructor(new SharedArrayBuffer(array.byteLength));
  out.set(array);
  return out;
}

/** A read clip's scene with each character's motion on shared memory. */
export function shareMotions(scene) {
  for (const c of scene.characters ?? []) if (ArrayBuffer.isView(c.motion)) c.motion = shared(c.motion);
  return scene;
}

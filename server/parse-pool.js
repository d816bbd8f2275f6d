// Uploads are read in worker threads, so a large or hostile file never stalls the event loop
// (a 40 MB bad BVH takes the reader about 6 s). Each worker has a heap limit and each read a
// time limit; a worker that passes either is terminated and replaced, and the upload refused.
import { Worker } from 'node:worker_threads';
import { ApiError } from './errors.js';
import { shownName } from './names.js';

const WORKER_URL = new URL('./parse-worker.js', import.meta.url);

/**
 * @param {{ workers:number, timeoutMs:number, memoryMb:number, log?:object }} opts
 * @returns {{ summarize(bytes: Uint8Array, name: string): Promise<object>, close(): Promise<void> }}
 */
export function parsePool({ workers, timeoutMs, memoryMb, log }) {
  const all = new Set(); // every live worker
  const idle = []; // ready workers without a job
  const queue = []; // jobs waiting for a worker: { bytes, name, resolve, reject }
  let starting = 0; // workers still loading the reader
  let closed = false;
  let nextId = 1;

  function spawn() {
    starting++;
    const w = new Worker(WORKER_URL, { resourceLimits: { maxOldGenerationSizeMb: memoryMb } });
    all.add(w);
    w.unref(); // an idle pool does not keep the process alive
    w.job = null;
    w.on('message', (msg) => {
      if (msg.ready) {
        w.ready = true;
        starting--;
        return release(w);
      }
      const job = w.job;
      if (!job || msg.id !== job.id) return;
      finish(w, job);
      if (msg.error) job.reject(Object.assign(new Error(msg.error.message), msg.error));
      else job.resolve(msg.summary);
      release(w);
    });
    w.on('error', (err) => lost(w, err));
    w.on('exit', (code) => lost(w, new Error(`parse worker exited with code ${code}`)));
  }

  function finish(w, job) {
    clearTimeout(job.timer);
    w.job = null;
  }

  // A worker that died (out of memory, a crash) or was stopped for taking too long.
  function lost(w, err) {
    if (w.gone) return;
    w.gone = true;
    all.delete(w);
    if (!w.ready) starting--;
    const i = idle.indexOf(w);
    if (i >= 0) idle.splice(i, 1);
    const job = w.job;
    if (job) {
      finish(w, job);
      if (err?.code === 'ERR_WORKER_OUT_OF_MEMORY') {
        log?.warn({ file: job.name }, 'reading an upload ran out of memory');
        job.reject(new ApiError(413, 'too_complex',
          `${shownName(job.name)}: reading this file needs more memory than the server allows (${memoryMb} MB).`));
      } else if (!job.timedOut) {
        log?.error({ err, file: job.name }, 'parse worker failed');
        job.reject(new ApiError(500, 'internal', 'Internal server error.'));
      }
    }
    if (!closed) pump();
  }

  function release(w) {
    if (w.gone) return;
    idle.push(w);
    pump();
  }

  function pump() {
    while (queue.length && idle.length) {
      const w = idle.pop();
      const job = queue.shift();
      job.id = nextId++;
      w.job = job;
      job.timer = setTimeout(() => {
        job.timedOut = true;
        job.reject(new ApiError(400, 'parse_timeout',
          `${shownName(job.name)}: reading the file took longer than ${timeoutMs / 1000} s; it was refused.`));
        w.terminate();
      }, timeoutMs);
      job.timer.unref?.();
      // The bytes move to the worker (no copy) when they own their whole buffer.
      const own = job.bytes.byteOffset === 0 && job.bytes.byteLength === job.bytes.buffer.byteLength;
      const buffer = own ? job.bytes.buffer : job.bytes.slice().buffer;
      w.postMessage({ id: job.id, buffer, name: job.name }, [buffer]);
    }
    // Start workers for the jobs left waiting, up to the pool size (lazily: none until needed).
    while (queue.length > starting && all.size < workers) spawn();
  }

  return {
    summarize(bytes, name) {
      if (closed) return Promise.reject(new ApiError(503, 'unavailable', 'The server is shutting down.'));
      return new Promise((resolve, reject) => {
        queue.push({ bytes, name, resolve, reject });
        pump();
      });
    },
    async close() {
      closed = true;
      for (const job of queue.splice(0)) job.reject(new ApiError(503, 'unavailable', 'The server is shutting down.'));
      // Every worker, idle or busy (a busy one rejects its job through `lost`).
      await Promise.all([...all].map((w) => w.terminate()));
    },
  };
}

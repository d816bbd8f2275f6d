// Uploads are read in child processes, so a large or hostile file never stalls the event loop
// (a 40 MB bad BVH takes the reader about 6 s) and never takes the server down with it. Threads
// are not enough: V8 may abort the whole process when a worker thread reaches its heap limit
// (nodejs/node#47224), which an ASCII FBX with millions of keys does. Each child has a heap
// limit (--max-old-space-size) and each read a time limit; a child that passes either, or dies
// any other way, is replaced, and its upload refused.
import { FRAME_LIMIT } from '../core/formats/limits.js';
import { fork } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { ApiError } from './errors.js';
import { shownName } from './names.js';

const CHILD_PATH = fileURLToPath(new URL('./parse-child.js', import.meta.url));
const STDERR_KEEP = 8192; // the end of a child's stderr, enough for V8's out-of-memory report
// How V8 reports a heap limit reached (and then aborts: SIGABRT, or exit code 134 via a shell).
const OUT_OF_MEMORY = /heap out of memory|Reached heap limit|Allocation failed/i;

const shuttingDown = () => new ApiError(503, 'unavailable', 'The server is shutting down.');

/**
 * @param {{ workers:number, timeoutMs:number, memoryMb:number, log?:object }} opts
 * @returns {{ summarize(bytes: Uint8Array, name: string, kind?: 'clip'|'rig'): Promise<object>, close(): Promise<void>,
 *   pids(): number[] }}
 */
export function parsePool({ workers, timeoutMs, memoryMb, maxFrames, log }) {
  const all = new Set(); // every live child
  const idle = []; // ready children without a job
  const queue = []; // jobs waiting for a child: { bytes, name, resolve, reject }
  let starting = 0; // children still loading the reader
  let closed = false;
  let nextId = 1;

  function spawn() {
    starting++;
    const c = fork(CHILD_PATH, [], {
      // Only the heap limit: the server's own flags (--inspect, --test, ...) are not for readers.
      execArgv: [`--max-old-space-size=${memoryMb}`],
      // The reader's frame limit: the server's setting, whatever the environment said.
      env: maxFrames ? { ...process.env, [FRAME_LIMIT.env]: String(maxFrames) } : process.env,
      // Structured clone over the pipe: the upload's bytes cross as a Uint8Array, not as JSON.
      serialization: 'advanced',
      stdio: ['ignore', 'ignore', 'pipe', 'ipc'],
    });
    all.add(c);
    c.job = null;
    c.stderrTail = '';
    // Settles when the child is gone for good (or never started: 'error' without a pid).
    c.exited = new Promise((resolve) => {
      c.once('close', resolve);
      c.once('error', () => c.pid === undefined && resolve());
    });
    // An idle pool does not keep the server's process alive (as the worker threads did not).
    c.unref();
    c.channel?.unref();
    c.stderr.unref?.();
    c.stderr.setEncoding('utf8');
    c.stderr.on('data', (d) => {
      c.stderrTail = (c.stderrTail + d).slice(-STDERR_KEEP);
    });
    c.on('message', (msg) => {
      if (msg?.ready) {
        c.ready = true;
        starting--;
        return release(c);
      }
      const job = c.job;
      if (!job || msg?.id !== job.id) return;
      finish(c, job);
      if (msg.error) job.reject(Object.assign(new Error(msg.error.message), msg.error));
      else job.resolve(msg.summary);
      release(c);
    });
    // 'close' comes after the child's exit and the end of its stderr, so the OOM report is in.
    c.on('close', (code, signal) => lost(c, { code, signal }));
    c.on('error', (err) => {
      // Failing to start or to send: the child is of no use. Its 'close' follows (and decides
      // the answer, once the stderr is in), unless it never started.
      log?.error({ err }, 'parse child failed');
      if (c.pid === undefined) lost(c, { err });
      else c.kill('SIGKILL');
    });
  }

  function finish(c, job) {
    clearTimeout(job.timer);
    c.job = null;
  }

  // A child that died (out of memory, a crash, killed from outside) or was stopped for taking
  // too long.
  function lost(c, { code, signal, err }) {
    if (c.gone) return;
    c.gone = true;
    all.delete(c);
    if (!c.ready) starting--;
    const i = idle.indexOf(c);
    if (i >= 0) idle.splice(i, 1);
    const job = c.job;
    if (job) {
      finish(c, job);
      if (job.timedOut) {
        // already answered
      } else if (closed) {
        job.reject(shuttingDown());
      } else if (OUT_OF_MEMORY.test(c.stderrTail)) {
        log?.warn({ file: job.name, code, signal }, 'reading an upload ran out of memory');
        job.reject(
          new ApiError(
            413,
            'too_complex',
            `${shownName(job.name)}: reading this file needs more memory than the server allows (${memoryMb} MB).`,
          ),
        );
      } else {
        log?.error({ err, code, signal, stderr: c.stderrTail, file: job.name }, 'parse child died');
        job.reject(
          new ApiError(
            500,
            'reader_failed',
            `${shownName(job.name)}: the process reading this file stopped unexpectedly; please try again.`,
          ),
        );
      }
    } else if (!closed && !c.killedByUs) {
      log?.warn({ err, code, signal, stderr: c.stderrTail }, 'an idle parse child died');
    }
    if (closed) return;
    // A warm reader is replaced at once, so the next upload does not wait for the reader to load;
    // one that died while starting is not (that could loop), the queue starts one when needed.
    if (c.ready && all.size < workers) spawn();
    pump();
  }

  function release(c) {
    if (c.gone) return;
    idle.push(c);
    pump();
  }

  function pump() {
    while (queue.length && idle.length) {
      const c = idle.pop();
      const job = queue.shift();
      job.id = nextId++;
      c.job = job;
      job.timer = setTimeout(() => {
        job.timedOut = true;
        job.reject(
          new ApiError(
            400,
            'parse_timeout',
            `${shownName(job.name)}: reading the file took longer than ${timeoutMs / 1000} s; it was refused.`,
          ),
        );
        c.killedByUs = true;
        c.kill('SIGKILL'); // a read can be stuck in synchronous code: no gentler signal reaches it
      }, timeoutMs);
      job.timer.unref?.();
      c.send({ id: job.id, bytes: job.bytes, name: job.name, kind: job.kind }, (err) => {
        if (err && !c.gone) c.emit('error', err);
      });
      job.bytes = null; // serialized into the pipe; the pool needs them no more
    }
    // Start children for the jobs left waiting, up to the pool size (lazily: none until needed).
    while (queue.length > starting && all.size < workers) spawn();
  }

  return {
    summarize(bytes, name, kind = 'clip') {
      if (closed) return Promise.reject(shuttingDown());
      return new Promise((resolve, reject) => {
        queue.push({ bytes, name, kind, resolve, reject });
        pump();
      });
    },
    /** The live children's process ids (tests kill one from outside, or check none is left). */
    pids() {
      return [...all].map((c) => c.pid).filter(Boolean);
    },
    async close() {
      closed = true;
      for (const job of queue.splice(0)) job.reject(shuttingDown());
      // Every child, idle or busy (a busy one rejects its job through `lost`); SIGKILL because a
      // busy one may be inside synchronous reader code. Resolves once every one has exited.
      const children = [...all];
      for (const c of children) {
        // Held again (they were unref'd), or the process could end before seeing them exit.
        c.ref();
        c.stderr.ref?.();
        c.killedByUs = true;
        c.kill('SIGKILL');
      }
      await Promise.all(children.map((c) => c.exited));
    },
  };
}

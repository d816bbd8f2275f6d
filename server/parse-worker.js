// Worker thread of parse-pool.js: reads one uploaded clip with the project's reader and posts
// back only what the server keeps (the summary), or the reader's error as plain fields.
import { parentPort } from 'node:worker_threads';
import { loadClipReader, sceneSummary } from './clip-reader.js';

const readClipFile = await loadClipReader();

parentPort.on('message', async ({ id, buffer, name }) => {
  try {
    const scene = await readClipFile(new Uint8Array(buffer), name);
    parentPort.postMessage({ id, summary: sceneSummary(scene) });
  } catch (err) {
    const { name: errName = 'Error', message = String(err), reason, file, line } = err ?? {};
    parentPort.postMessage({ id, error: { name: errName, message, reason, file, line, stack: err?.stack } });
  }
});
parentPort.postMessage({ ready: true });

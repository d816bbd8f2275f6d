// Child process of parse-pool.js (forked with --max-old-space-size): reads uploaded clips with
// the project's readers (clips, and rigs with kind 'rig') and sends back only what the server
// keeps (the summary), or the reader's error as plain fields. A process, not a thread, because V8
// may abort the whole process when a heap limit is reached (nodejs/node#47224): here that kills
// this child, never the server.
import { Worker } from 'node:worker_threads';
import { loadClipReader, readRigFile, sceneSummary, summarizeRig } from './clip-reader.js';

// The parent gone (its IPC channel closed): nothing will ask for or wait on a read any more.
process.on('disconnect', () => process.exit(0));

// 'disconnect' is only seen between reads, and one read may run for a long time inside the
// reader; a watchdog thread (its own event loop) notices a dead parent mid-read too and ends
// this process, so a SIGKILLed server leaves no reader behind.
const watchdog = new Worker(
  `
  const { workerData: { ppid, self } } = require('node:worker_threads');
  setInterval(() => {
    try { process.kill(ppid, 0); } catch (err) { if (err.code === 'ESRCH') process.kill(self, 'SIGKILL'); }
  }, 500);
`,
  {
    eval: true,
    workerData: { ppid: process.ppid, self: process.pid },
    resourceLimits: { maxOldGenerationSizeMb: 8 },
  },
);
watchdog.unref();

const readClipFile = await loadClipReader();

process.on('message', async ({ id, bytes, name, kind }) => {
  let msg;
  try {
    // A rig (a character to retarget onto) goes through the same limits as a clip: its reader
    // (three's GLTF/FBX loaders) can take as much memory and time as a motion file's.
    msg = {
      id,
      summary:
        kind === 'rig' ? summarizeRig(await readRigFile(bytes, name)) : sceneSummary(await readClipFile(bytes, name)),
    };
  } catch (err) {
    const { name: errName = 'Error', message = String(err), reason, file, line } = err ?? {};
    msg = { id, error: { name: errName, message, reason, file, line, stack: err?.stack } };
  }
  if (process.connected) process.send(msg);
});
process.send({ ready: true });

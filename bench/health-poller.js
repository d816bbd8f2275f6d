// The /api/health poller of bench/load.mjs, in a worker thread of its own: the main thread is
// busy building and sending 60 uploads, and its stalls must not count as the server's latency.
import { parentPort, workerData } from 'node:worker_threads';

const { url, everyMs } = workerData;
const ms = [];
const failures = [];
let slowest = { ms: 0, atS: null };
let loading = true;
parentPort.on('message', () => {
  loading = false;
});
const start = performance.now();
while (loading) {
  const t0 = performance.now();
  try {
    const res = await fetch(`${url}/api/health`, { signal: AbortSignal.timeout(10_000) });
    await res.arrayBuffer();
    const took = performance.now() - t0;
    if (res.status !== 200) failures.push(res.status);
    else ms.push(took);
    // when the slowest answer was asked for, from the start: which client caused it
    if (took > slowest.ms) slowest = { ms: took, atS: (t0 - start) / 1000 };
  } catch (err) {
    failures.push(err.name);
  }
  await new Promise((r) => setTimeout(r, everyMs));
}
parentPort.postMessage({ ms, failures, slowestAtS: slowest.atS });

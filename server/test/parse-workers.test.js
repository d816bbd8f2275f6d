// Uploads are read off the event loop (issue 16): /api/health answers in under 100 ms while a
// large bad BVH is being read; a read past its time or memory limit is refused and its reader
// process replaced (the memory case once aborted the whole server, when readers were threads).
// The health check runs here, the server (node server/main.js) and the uploader each in their
// own process, so what is timed is the server's event loop, not this one's.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFile } from 'node:child_process';
import { startApp, upload, rmrf, tinyBvh, largeBadBvh, freePort, startServer, tempDataDir } from './helpers.js';

const HEALTH_BUDGET_MS = 100;
// On this shared 2-core machine (load average near 20 while others build) an idle server's
// slowest /api/health out of 250 was 400 ms, median 2 ms: the scheduler, not the server. So the
// budget holds for the 95th percentile, and no check may wait a second; reading in the event
// loop instead blocked every check for the whole read (5-6 s for this file).
const BLOCKED_MS = 1000;

const big = largeBadBvh(16);

/**
 * An ASCII FBX of about `mb` MB whose one animation curve holds millions of keys: three's
 * ASCII parser keeps every value as a JS number on the heap (the BVH reader streams motion into
 * one typed array outside the heap, so a BVH no longer makes a read heap-bound).
 */
function heapHeavyFbx(mb) {
  const text = fs.readFileSync(new URL('../../tests/fixtures/fbx/two-bone-ascii.fbx', import.meta.url), 'latin1');
  const count = Math.floor((mb * 1024 * 1024) / 8);
  const values = Array.from({ length: count }, (_, i) => (i % 1000) / 10).join(',');
  return Buffer.from(
    text.replace(/KeyValueFloat: \*5 \{\s*a: [^\n]*/, `KeyValueFloat: *${count} {\n\t\t\ta: ${values}`),
    'latin1',
  );
}
let server;
let url;
let dataDir;
let bigFile;

/** Uploads a file from another process; -> { status, body }. */
function uploadFromChild(file, name) {
  const script = `const bytes = require('fs').readFileSync(process.argv[1]); const form = new FormData();
    form.append('f', new Blob([bytes]), process.argv[2]);
    fetch(process.argv[3] + '/api/clips', { method: 'POST', body: form })
      .then(async (r) => console.log(JSON.stringify({ status: r.status, body: await r.json() })));`;
  return new Promise((resolve, reject) => {
    execFile(process.execPath, ['-e', script, file, name, url], { timeout: 120_000 }, (err, stdout) => {
      if (err) reject(err);
      else resolve(JSON.parse(stdout));
    });
  });
}

before(async () => {
  dataDir = tempDataDir();
  bigFile = path.join(dataDir, 'big-bad.bvh'); // beside the data, removed with it
  fs.writeFileSync(bigFile, big);
  const port = await freePort();
  url = `http://127.0.0.1:${port}`;
  server = startServer({ PORT: String(port), DATA_DIR: path.join(dataDir, 'data'), PARSE_WORKERS: '1' });
  await server.ready;
  const warm = await upload(url, [{ name: 'warm.bvh', bytes: tinyBvh() }]); // starts the reader
  assert.equal(warm.res.status, 201);
});
after(async () => {
  server.child.kill('SIGTERM');
  await server.exited;
  rmrf(dataDir);
});

test('/api/health answers in under 100 ms (95th percentile; none blocked) while a 16 MB bad BVH is read', async () => {
  let done = false;
  const t0 = performance.now();
  const up = uploadFromChild(bigFile, 'big-bad.bvh').finally(() => {
    done = true;
  });
  const latencies = [];
  while (!done) {
    const t = performance.now();
    const res = await fetch(`${url}/api/health`);
    await res.json();
    latencies.push(performance.now() - t);
    await new Promise((r) => setTimeout(r, 20));
  }
  const { status, body } = await up;
  const took = performance.now() - t0;
  assert.equal(status, 400, JSON.stringify(body));
  assert.equal(body.error, 'malformed_file');
  assert.match(body.detail, /big-bad\.bvh:\d+: /, "the reader's own message, with the line");
  const sorted = [...latencies].sort((x, y) => x - y);
  const worst = sorted.at(-1);
  console.log(
    `# upload answered in ${took.toFixed(0)} ms; ${latencies.length} health checks, ` +
      `median ${sorted[sorted.length >> 1].toFixed(1)} ms, ` +
      `p95 ${sorted[Math.floor(sorted.length * 0.95)].toFixed(1)} ms, ` +
      `worst ${worst.toFixed(1)} ms`,
  );
  assert.ok(
    latencies.length >= 10,
    `the read overlapped ${latencies.length} health checks (took ${took.toFixed(0)} ms)`,
  );
  const p95 = sorted[Math.floor(sorted.length * 0.95)];
  assert.ok(p95 < HEALTH_BUDGET_MS, `95th percentile /api/health ${p95.toFixed(1)} ms`);
  assert.ok(worst < BLOCKED_MS, `worst /api/health ${worst.toFixed(1)} ms: ${latencies.map((l) => l.toFixed(0))}`);
});

test('a read past the time limit is refused (400 parse_timeout); the next upload is read by a new reader', async () => {
  const quick = await startApp({ parseWorkers: 1, parseTimeoutMs: 200 });
  try {
    // 48 MB: the streaming reader reads the 16 MB file in about 0.2-0.3 s, at the limit itself
    const { res, body } = await upload(quick.url, [{ name: 'slow.bvh', bytes: largeBadBvh(48) }]);
    assert.equal(res.status, 400, JSON.stringify(body));
    assert.deepEqual(Object.keys(body).sort(), ['detail', 'error']);
    assert.equal(body.error, 'parse_timeout');
    assert.match(body.detail, /slow\.bvh: reading the file took longer than 0\.2 s/);
    // The stopped reader is replaced; a small file (the reader loads in well under the limit
    // once warm, so allow a retry for the cold start) goes through.
    let ok;
    for (let i = 0; i < 5 && ok?.res.status !== 201; i++) {
      ok = await upload(quick.url, [{ name: 'small.bvh', bytes: tinyBvh() }]);
    }
    assert.equal(ok.res.status, 201, JSON.stringify(ok.body));
  } finally {
    await quick.close();
    rmrf(quick.dataDir);
  }
});

test('a read that needs more than the reader heap is refused (413 too_complex); the next one works', async () => {
  const tight = await startApp({ parseWorkers: 1, parseMemoryMb: 32 });
  try {
    const { res, body } = await upload(tight.url, [{ name: 'huge.fbx', bytes: heapHeavyFbx(16) }]);
    assert.equal(res.status, 413, JSON.stringify(body));
    assert.equal(body.error, 'too_complex');
    assert.match(body.detail, /huge\.fbx: reading this file needs more memory than the server allows \(32 MB\)/);
    // The server lived through it (with worker threads, this process died of SIGABRT here).
    const health = await fetch(`${tight.url}/api/health`);
    assert.equal(health.status, 200);
    const ok = await upload(tight.url, [{ name: 'small.bvh', bytes: tinyBvh() }]);
    assert.equal(ok.res.status, 201, JSON.stringify(ok.body));
  } finally {
    await tight.close();
    rmrf(tight.dataDir);
  }
});

// npm run bench:load: the server under hostile load, all at once on 127.0.0.1 only:
//   - BENCH_LOAD_UPLOADS (50) concurrent uploads of the CMU takes (read in place, never copied),
//   - BENCH_LOAD_DRIPS (10) slow clients dripping a few bytes of an upload every 200 ms until
//     the server drops them (REQUEST_TIMEOUT_MS, BENCH_LOAD_REQUEST_TIMEOUT_MS = 10 s here so
//     the run stays short; the product's default is 120 s),
//   - one worst-case file: a CMU take's motion repeated to just under MAX_UPLOAD_MB (a valid BVH,
//     the largest the limits admit), built in memory,
// while /api/health is polled every 20 ms (from a worker thread: health-poller.js). Prints health
// latency percentiles, upload statuses, the server's open file descriptors and RSS (and its
// reader children's) before, at peak and after, and whether the dripping clients were dropped
// and their partial bytes removed.
// Also writes build/bench/load.json. The whole run is bounded by RUN_MS and stops by itself.
import fs from 'node:fs';
import os from 'node:os';
import net from 'node:net';
import path from 'node:path';
import { Worker } from 'node:worker_threads';
import { repoRoot, cmuFiles } from '../tests/data-dir.js';
import { startServer } from '../tests/services/server-process.js';

const UPLOADS = Number(process.env.BENCH_LOAD_UPLOADS || 50);
const DRIPS = Number(process.env.BENCH_LOAD_DRIPS || 10);
const MAX_UPLOAD_MB = Number(process.env.MAX_UPLOAD_MB || 64);
const REQUEST_TIMEOUT_MS = Number(process.env.BENCH_LOAD_REQUEST_TIMEOUT_MS || 10_000);
const HEALTH_EVERY_MS = 20;
const RUN_MS = 180_000; // a watchdog: past this the server is killed and the run fails
const outDir = path.join(repoRoot, 'build', 'bench');

/** A valid BVH of just under `mb` MB: the take's hierarchy and its motion lines repeated. */
function worstCaseBvh(bytes, mb) {
  const text = bytes.toString('latin1').replace(/\r/g, '');
  const [head, motion] = text.split(/\nMOTION\n/);
  const lines = motion.split('\n').slice(2).filter(Boolean);
  // room for the multipart envelope and the MOTION header under the upload limit
  const budget = mb * 1024 * 1024 - head.length - 64 * 1024;
  const body = [];
  for (let size = 0; size + lines[body.length % lines.length].length + 1 < budget;) {
    const line = lines[body.length % lines.length];
    body.push(line);
    size += line.length + 1;
  }
  return Buffer.from(`${head}\nMOTION\nFrames: ${body.length}\nFrame Time: 0.008333\n${body.join('\n')}\n`, 'latin1');
}

/** fd count and VmRSS (kB) of a process, or null once it is gone. */
function procStats(pid) {
  try {
    const fds = fs.readdirSync(`/proc/${pid}/fd`).length;
    const rssKb = Number(/VmRSS:\s+(\d+)/.exec(fs.readFileSync(`/proc/${pid}/status`, 'utf8'))?.[1] ?? 0);
    return { fds, rssKb };
  } catch {
    return null;
  }
}
function childPids(pid) {
  try {
    return fs
      .readdirSync(`/proc/${pid}/task`)
      .flatMap((t) =>
        fs.readFileSync(`/proc/${pid}/task/${t}/children`, 'utf8').trim().split(/\s+/).filter(Boolean).map(Number),
      );
  } catch {
    return [];
  }
}
/** The temp files of uploads being received, anywhere under the data folder. */
function tempFiles(dir) {
  return fs.readdirSync(dir, { recursive: true }).filter((f) => path.basename(String(f)).startsWith('.tmp-'));
}
function sample(pid, dataDir) {
  const server = procStats(pid);
  const children = childPids(pid)
    .map((c) => ({ pid: c, ...procStats(c) }))
    .filter((c) => c.rssKb !== undefined);
  return {
    fds: server?.fds ?? null,
    rssMb: server ? server.rssKb / 1024 : null,
    readers: children.length,
    readersRssMb: children.reduce((s, c) => s + (c.rssKb || 0), 0) / 1024,
    tempFiles: tempFiles(dataDir).length,
  };
}

async function upload(url, file) {
  const form = new FormData();
  form.append('file', new Blob([file.bytes]), file.name);
  const t0 = performance.now();
  try {
    const res = await fetch(`${url}/api/clips`, { method: 'POST', body: form, signal: AbortSignal.timeout(RUN_MS) });
    const body = await res.json().catch(() => null);
    return { status: res.status, ms: performance.now() - t0, error: res.status === 201 ? null : body };
  } catch (err) {
    return { status: `client error: ${err.cause?.code || err.name}`, ms: performance.now() - t0 };
  }
}

/** A client that sends an upload's headers and first part header, then 4 bytes every 200 ms. */
function drip(port) {
  return new Promise((resolve) => {
    const boundary = 'duetdrip';
    const head =
      `--${boundary}\r\nContent-Disposition: form-data; name="file"; filename="drip.bvh"\r\n` +
      'Content-Type: application/octet-stream\r\n\r\nHIERARCHY\n';
    const socket = net.connect(port, '127.0.0.1');
    const t0 = performance.now();
    let sent = 0;
    let answer = '';
    let timer;
    socket.on('connect', () => {
      // A Content-Length the drip will never reach: the server waits for the body it announced.
      socket.write(
        `POST /api/clips HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 1000000\r\n` +
          `Content-Type: multipart/form-data; boundary=${boundary}\r\n\r\n${head}`,
      );
      timer = setInterval(() => {
        if (socket.writable) {
          socket.write('0 0 ');
          sent += 4;
        }
      }, 200);
    });
    socket.on('data', (d) => {
      answer += d;
    });
    socket.on('error', () => {}); // a reset is one way to be dropped; 'close' follows
    socket.on('close', () => {
      clearInterval(timer);
      resolve({
        dropped: true,
        afterMs: performance.now() - t0,
        bytesDripped: sent,
        status: Number(/^HTTP\/1\.1 (\d+)/.exec(answer)?.[1]) || null,
      });
    });
    // Never drip past the run: a server that never drops the client is reported as such.
    setTimeout(() => {
      if (socket.destroyed) return;
      clearInterval(timer);
      resolve({ dropped: false });
      socket.destroy();
    }, RUN_MS / 2).unref();
  });
}

const pct = (sorted, p) => (sorted.length ? sorted[Math.min(sorted.length - 1, Math.floor(p * sorted.length))] : null);
const counts = (xs) => xs.reduce((m, x) => ({ ...m, [x]: (m[x] || 0) + 1 }), {});

const dataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-bench-load-'));
const cmu = cmuFiles().map((f) => ({ name: path.basename(f), bytes: fs.readFileSync(f) }));
const largest = cmu.reduce((a, b) => (b.bytes.length > a.bytes.length ? b : a));
const worst = { name: 'worst-case.bvh', bytes: worstCaseBvh(largest.bytes, MAX_UPLOAD_MB) };
const server = await startServer({
  DATA_DIR: dataDir,
  MAX_UPLOAD_MB: String(MAX_UPLOAD_MB),
  REQUEST_TIMEOUT_MS: String(REQUEST_TIMEOUT_MS),
});
const watchdog = setTimeout(() => {
  console.error(`the run took over ${RUN_MS} ms; stopping the server`);
  server.child.kill('SIGKILL');
  process.exit(1);
}, RUN_MS);
const pid = server.child.pid;
const port = Number(new URL(server.url).port);
try {
  await fetch(`${server.url}/api/health`).then((r) => r.arrayBuffer()); // the first connection, out of the figures
  const before = sample(pid, dataDir);
  const peak = { fds: 0, rssMb: 0, readers: 0, readersRssMb: 0, tempFiles: 0 };
  const sampler = setInterval(() => {
    const s = sample(pid, dataDir);
    for (const k of Object.keys(peak)) peak[k] = Math.max(peak[k], s[k] ?? 0);
  }, 50);

  const poller = new Worker(new URL('./health-poller.js', import.meta.url), {
    workerData: { url: server.url, everyMs: HEALTH_EVERY_MS },
  });
  const polled = new Promise((resolve, reject) => {
    poller.once('message', resolve);
    poller.once('error', reject);
  });

  const t0 = performance.now();
  const [uploads, worstResult, drips] = await Promise.all([
    Promise.all(Array.from({ length: UPLOADS }, (_, i) => upload(server.url, cmu[i % cmu.length]))),
    upload(server.url, worst),
    Promise.all(Array.from({ length: DRIPS }, () => drip(port))),
  ]);
  const loadSeconds = (performance.now() - t0) / 1000;
  poller.postMessage('stop');
  const health = await polled;
  clearInterval(sampler);
  await new Promise((r) => setTimeout(r, 2000)); // the readers and sockets settle
  const after = sample(pid, dataDir);
  const lat = health.ms.sort((a, b) => a - b);
  const upMs = uploads.map((u) => u.ms).sort((a, b) => a - b);
  const result = {
    date: new Date().toISOString(),
    cores: os.availableParallelism(),
    loadAverage: os.loadavg()[0],
    settings: { uploads: UPLOADS, drips: DRIPS, maxUploadMb: MAX_UPLOAD_MB, requestTimeoutMs: REQUEST_TIMEOUT_MS },
    loadSeconds,
    health: {
      polls: lat.length + health.failures.length,
      failures: counts(health.failures),
      p50Ms: pct(lat, 0.5),
      p95Ms: pct(lat, 0.95),
      p99Ms: pct(lat, 0.99),
      maxMs: lat.at(-1) ?? null,
      slowestAtS: health.slowestAtS,
    },
    uploads: {
      statuses: counts(uploads.map((u) => u.status)),
      p50Ms: pct(upMs, 0.5),
      maxMs: upMs.at(-1),
      errors: uploads
        .filter((u) => u.status !== 201)
        .slice(0, 3)
        .map((u) => u.error),
    },
    worstCase: {
      mb: worst.bytes.length / 1048576,
      status: worstResult.status,
      ms: worstResult.ms,
      error: worstResult.error,
    },
    drips: {
      dropped: drips.filter((d) => d.dropped).length,
      of: DRIPS,
      statuses: counts(drips.map((d) => d.status)),
      afterMs: drips
        .map((d) => d.afterMs)
        .filter(Boolean)
        .sort((a, b) => a - b),
      bytesDripped: drips.map((d) => d.bytesDripped),
    },
    server: { before, peak, after },
    tempFilesAfter: after.tempFiles,
  };
  const f = (x, d = 1) => (x == null ? '-' : x.toFixed(d));
  const row = (name, s) =>
    `| ${name} | ${s.fds} | ${f(s.rssMb)} | ${s.readers} | ${f(s.readersRssMb)} | ${s.tempFiles} |`;
  const md = [
    `# Load: ${UPLOADS} CMU uploads + ${DRIPS} dripping clients + a ${f(result.worstCase.mb)} MB BVH, at once ` +
      `(${result.cores} cores, load average ${f(result.loadAverage)}, ${result.date.slice(0, 10)})`,
    '',
    `Under load for ${f(loadSeconds)} s. /api/health every ${HEALTH_EVERY_MS} ms: ${result.health.polls} polls, ` +
      `p50 ${f(result.health.p50Ms)} ms, p95 ${f(result.health.p95Ms)} ms, p99 ${f(result.health.p99Ms)} ms, ` +
      `max ${f(result.health.maxMs)} ms (asked ${f(result.health.slowestAtS)} s in); ` +
      `failures ${JSON.stringify(result.health.failures)}.`,
    `Uploads: statuses ${JSON.stringify(result.uploads.statuses)}, p50 ${f(result.uploads.p50Ms, 0)} ms, ` +
      `max ${f(result.uploads.maxMs, 0)} ms.`,
    `Worst case (${f(result.worstCase.mb)} MB BVH): ${result.worstCase.status} in ${f(result.worstCase.ms, 0)} ms.`,
    `Dripping clients: ${result.drips.dropped} of ${DRIPS} dropped ` +
      `(statuses ${JSON.stringify(result.drips.statuses)}) ` +
      `after ${f(result.drips.afterMs[0], 0)}-${f(result.drips.afterMs.at(-1), 0)} ms ` +
      `(REQUEST_TIMEOUT_MS ${REQUEST_TIMEOUT_MS}); temp files under DATA_DIR afterwards: ${after.tempFiles} ` +
      `(${peak.tempFiles} at peak).`,
    '',
    '| server | open fds | RSS MB | reader children | readers RSS MB | temp files |',
    '|---|---|---|---|---|---|',
    row('before', before),
    row('peak', peak),
    row('after (+2 s)', after),
    '',
    'Peak is the largest of each column over 50 ms samples, not one instant.',
  ].join('\n');
  console.log(md);
  fs.mkdirSync(outDir, { recursive: true });
  fs.writeFileSync(path.join(outDir, 'load.json'), JSON.stringify(result, null, 2));
  fs.writeFileSync(path.join(outDir, 'load.md'), md + '\n');
} finally {
  clearTimeout(watchdog);
  await server.stop();
  fs.rmSync(dataDir, { recursive: true, force: true });
}

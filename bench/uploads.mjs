// npm run bench:uploads: uploads per second and latency (p50, p95) of POST /api/clips for the
// embedded store (SQLite + files, one process: it is single-process by design) and the studio
// store (PostgreSQL + SeaweedFS's S3) with 1 and 2 server processes behind the client, which
// spreads requests round-robin. Everything on this machine, on loopback ports, throw-away data.
// Prints a markdown table (also build/bench/uploads.md and .json).
//   BENCH_UPLOADS (default 400) uploads per configuration, BENCH_CONCURRENCY (default 16) at once.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { repoRoot, cmuFiles } from '../tests/data-dir.js';
import { startStudioServices } from '../tests/services/studio.js';
import { startServer } from '../tests/services/server-process.js';

const N = Number(process.env.BENCH_UPLOADS || 400);
const CONCURRENCY = Number(process.env.BENCH_CONCURRENCY || 16);
const outDir = path.join(repoRoot, 'build', 'bench');
fs.mkdirSync(outDir, { recursive: true });

// A mix like an editor's: mostly small clips, every tenth a real CMU take (~200-900 KB).
const cmu = cmuFiles().map((f) => ({ name: path.basename(f), bytes: fs.readFileSync(f) }));
function clip(i) {
  if (i % 10 === 0) return cmu[(i / 10) % cmu.length];
  const lines = [
    'HIERARCHY',
    'ROOT Hips',
    '{',
    '  OFFSET 0 0 0',
    '  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation',
    '  End Site',
    '  {',
    '    OFFSET 0 10 0',
    '  }',
    '}',
    'MOTION',
    `Frames: ${20 + (i % 50)}`,
    'Frame Time: 0.033333',
  ];
  for (let f = 0; f < 20 + (i % 50); f++) lines.push(`${f} ${i} 0 0 0 0`);
  return { name: `b${i}.bvh`, bytes: Buffer.from(lines.join('\n') + '\n') };
}

async function run(urls) {
  const lat = [];
  let next = 0;
  let failed = 0;
  const t0 = performance.now();
  await Promise.all(
    Array.from({ length: CONCURRENCY }, async () => {
      while (next < N) {
        const i = next++;
        const c = clip(i);
        const form = new FormData();
        form.append('file', new Blob([c.bytes]), c.name);
        const s = performance.now();
        const res = await fetch(`${urls[i % urls.length]}/api/clips`, { method: 'POST', body: form });
        await res.arrayBuffer();
        if (res.status !== 201) failed++;
        lat.push(performance.now() - s);
      }
    }),
  );
  const secs = (performance.now() - t0) / 1000;
  lat.sort((a, b) => a - b);
  const q = (p) => lat[Math.min(lat.length - 1, Math.floor(p * lat.length))];
  return { uploadsPerSecond: N / secs, p50Ms: q(0.5), p95Ms: q(0.95), failed };
}

async function withServers(count, env, fn) {
  const servers = [];
  try {
    for (let i = 0; i < count; i++) servers.push(await startServer(env(i)));
    await run(servers.map((s) => s.url)); // warm-up pass: JIT, connection pools, the bucket
    return await fn(servers.map((s) => s.url));
  } finally {
    await Promise.all(servers.map((s) => s.stop()));
  }
}

const rows = [];
const dataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-bench-'));
try {
  rows.push({
    store: 'embedded (SQLite + files)',
    processes: 1,
    ...(await withServers(1, () => ({ DATA_DIR: dataDir }), run)),
  });
} finally {
  fs.rmSync(dataDir, { recursive: true, force: true });
}
const services = await startStudioServices();
try {
  for (const count of [1, 2]) {
    const env = () => ({ ...services.env, DATABASE_SCHEMA: `bench_${count}`, S3_PREFIX: `bench${count}/` });
    rows.push({ store: 'PostgreSQL + S3 (SeaweedFS)', processes: count, ...(await withServers(count, env, run)) });
  }
} finally {
  await services.stop();
}

const md = [
  `# Uploads: ${N} per row, ${CONCURRENCY} at once, every tenth a CMU take (${os.availableParallelism()} cores, ` +
    `${new Date().toISOString().slice(0, 10)})`,
  '',
  '| store | processes | uploads/s | p50 ms | p95 ms | failed |',
  '|---|---|---|---|---|---|',
  ...rows.map(
    (r) =>
      `| ${r.store} | ${r.processes} | ${r.uploadsPerSecond.toFixed(1)} | ${r.p50Ms.toFixed(1)} | ` +
      `${r.p95Ms.toFixed(1)} | ${r.failed} |`,
  ),
  '',
  'The embedded store is one process by design (SQLite and the data folder belong to it).',
].join('\n');
console.log(md);
fs.writeFileSync(path.join(outDir, 'uploads.md'), md + '\n');
fs.writeFileSync(path.join(outDir, 'uploads.json'), JSON.stringify(rows, null, 2));

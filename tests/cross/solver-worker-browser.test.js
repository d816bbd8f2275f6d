// The solver worker in Chromium: web/src/solver/solver-client.js starts solver.worker.js as
// a module worker (unbundled ES modules, as the Vite dev server serves them), which loads
// /wasm/duet.js with its pthread pool in nested workers, in a cross-origin-isolated page.
// The page has a CSP like server/headers.js (no 'unsafe-eval'). Compares the worker's mesh
// edges with the same module's in Node.
// Needs `node scripts/build.mjs` and Debian's chromium. SPDX-License-Identifier: GPL-3.0-or-later
import assert from 'node:assert/strict';
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { fileURLToPath } from 'node:url';
import { launchBrowser } from '../e2e/helpers/browser.js';

import { disposeDuetModule, interactionMeshEdges, loadDuetModule } from '../../core/solver/wasm-module.js';
import { parseBVH, writeBVH } from '../../core/formats/bvh.js';
import { cmuFiles } from '../data-dir.js';

const repoRoot = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const TYPES = {
  '.js': 'text/javascript',
  '.mjs': 'text/javascript',
  '.wasm': 'application/wasm',
  '.html': 'text/html',
  '.json': 'application/json',
};

const PAGE = `<!doctype html><meta charset="utf-8"><title>solver worker</title>
<script type="module" src="/page.js"></script>`;
const PAGE_JS = `
import { createSolverClient } from '/src/solver/solver-client.js';
window.run = async (points) => {
  const client = createSolverClient();
  try {
    const info = await client.ready;
    const edges = await client.meshEdges(new Float64Array(points));
    const poly = await client.supportPolygon(new Float64Array([0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.5]));
    let badError = null;
    try { await client.meshEdges(new Float64Array([0, 0, NaN])); } catch (e) { badError = e.message; }
    return { info, edges: Array.from(edges), poly: Array.from(poly), badError, isolated: crossOriginIsolated };
  } finally { client.dispose(); }
};
// a clip read and a BVH written in the worker, with their progress
window.files = async (bytes, name) => {
  const client = createSolverClient();
  try {
    const readProgress = [], writeProgress = [];
    const onRead = (f) => readProgress.push(f), onWrite = (f) => writeProgress.push(f);
    const { scene, bytes: back } = await client.readClip(new Uint8Array(bytes), name, { onProgress: onRead });
    const blob = await client.writeBVH(scene.characters[0], { onProgress: onWrite, framesPerChunk: 100 });
    let bad = null;
    let badFile = null;
    try {
      await client.readClip(new TextEncoder().encode('HIERARCHY ROOT'), 'bad.bvh');
    } catch (e) {
      bad = e.message;
      badFile = e.file;
    }
    return { frames: scene.frameCount, motion: Array.from(scene.characters[0].motion.slice(0, 200)),
      text: await blob.text(), readProgress, writeProgress, bad, badFile, bytesBack: back.length };
  } finally { client.dispose(); }
};
window.pageReady = true;
`;

let server, base, browser;

before(async () => {
  server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://x').pathname;
    let file = null;
    if (url === '/') file = null;
    else if (url.startsWith('/wasm/')) file = path.join(repoRoot, 'public', url);
    else if (url.startsWith('/src/solver/')) file = path.join(repoRoot, 'web', url);
    else if (url.startsWith('/core/')) file = path.join(repoRoot, url);
    const headers = {
      'Cross-Origin-Opener-Policy': 'same-origin',
      'Cross-Origin-Embedder-Policy': 'require-corp',
      'Cache-Control': 'no-store',
      // as strict as server/headers.js: no 'unsafe-eval', so the worker must not eval
      'Content-Security-Policy': "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'",
    };
    if (url === '/' || url === '/page.js') {
      res.writeHead(200, { ...headers, 'Content-Type': url === '/' ? 'text/html' : 'text/javascript' });
      res.end(url === '/' ? PAGE : PAGE_JS);
      return;
    }
    if (!file || !file.startsWith(repoRoot) || !fs.existsSync(file)) {
      res.writeHead(404, headers);
      res.end('not found');
      return;
    }
    res.writeHead(200, { ...headers, 'Content-Type': TYPES[path.extname(file)] || 'application/octet-stream' });
    res.end(fs.readFileSync(file));
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  base = `http://127.0.0.1:${server.address().port}`;
  browser = await launchBrowser();
});

after(async () => {
  if (browser) await browser.close();
  if (server) server.close();
});

test('the solver worker in Chromium: ready, meshEdges, supportPolygon and errors as in the Node module', async (t) => {
  assert.ok(
    fs.existsSync(path.join(repoRoot, 'public/wasm/duet.js')),
    'public/wasm/duet.js missing: run node scripts/build.mjs',
  );
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(base + '/');
  await page.waitForFunction(() => window.pageReady === true);
  let seed = 3;
  const rnd = () => (seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648;
  const points = Array.from({ length: 62 * 3 }, rnd);
  const r = await page.evaluate((p) => window.run(p), points);
  t.diagnostic(`worker ready: ${JSON.stringify(r.info)}`);
  assert.equal(r.isolated, true);
  assert.equal(r.info.crossOriginIsolated, true);
  assert.match(r.info.version, /^duet-engine .*\(wasm, pthreads/);
  assert.ok(r.info.threads >= 1);
  assert.deepEqual(r.poly, [0, 0, 1, 0, 1, 1, 0, 1]);
  assert.match(r.badError || '', /multiple of 3|invalid/);

  const module = await loadDuetModule();
  try {
    assert.deepEqual(r.edges, Array.from(interactionMeshEdges(module, new Float64Array(points))));
  } finally {
    disposeDuetModule(module);
  }
  assert.deepEqual(errors, []);
  await page.close();
});

test('the worker reads a clip and writes a BVH off the page, with progress, as Node does', async () => {
  const file = cmuFiles().find((f) => f.endsWith('22_17.bvh')) ?? cmuFiles()[0];
  const bytes = fs.readFileSync(file);
  const page = await browser.newPage();
  await page.goto(base + '/');
  await page.waitForFunction(() => window.pageReady === true);
  const r = await page.evaluate(([b, n]) => window.files(b, n), [Array.from(bytes), path.basename(file)]);
  const own = parseBVH(bytes, { file: path.basename(file) });
  assert.equal(r.frames, own.frameCount);
  assert.deepEqual(r.motion, Array.from(own.motion.slice(0, 200)));
  assert.equal(r.text, writeBVH(own));
  assert.ok(r.readProgress.length >= 2 && r.readProgress.at(-1) === 1, `read progress ${r.readProgress}`);
  assert.ok(r.writeProgress.length > 2 && r.writeProgress.at(-1) === 1, `write progress ${r.writeProgress}`);
  assert.match(r.bad ?? '', /bad\.bvh/);
  assert.equal(r.badFile, 'bad.bvh', "the reader's error keeps its fields across the worker");
  assert.equal(r.bytesBack, bytes.length, 'the file bytes come back from the worker');
  await page.close();
});

// A headless Chromium page for the solver worker's benchmarks: serves web/src, core, bench and the
// WASM files (public/wasm, or DUET_WASM_DIR's) with the cross-origin isolation headers, the solver
// input as /scene.bin and the benchmark's page script as /page.js; runs fn(page) once the page
// is ready and closes everything. Each call launches its own browser: nothing compiled carries over.
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { chromium } from 'playwright-core';
import { CHROMIUM_ARGS, CHROMIUM_PATH, launchBrowser } from '../tests/e2e/helpers/browser.js';
import { NO_CACHE } from '../server/headers.js';
import { repoRoot } from '../tests/data-dir.js';
import { encodeSolverInput } from '../core/solver/solver-input.js';

const PROFILE_PORT = Number(process.env.DUET_BENCH_PROFILE_PORT || 18431);
// extra switches for a kept profile, e.g. --js-flags=--wasm-caching-timeout-ms=0 (BENCHMARKS.md)
const EXTRA = (process.env.DUET_BENCH_CHROMIUM_ARGS || '').split(' ').filter(Boolean);
const TYPES = { '.js': 'text/javascript', '.mjs': 'text/javascript', '.wasm': 'application/wasm' };
// the folder holding wasm/ (DUET_WASM_DIR names that wasm/ folder)
const wasmRoot = (wasmDir = process.env.DUET_WASM_DIR) =>
  wasmDir ? path.dirname(wasmDir) : path.join(repoRoot, 'public');

/**
 * withSolverPage(input (a solver input, or its encoded bytes), pageJs, fn(page, browser),
 *   { wasmDir, profileDir, args }) -> fn's result; wasmDir: the WASM files' folder (default DUET_WASM_DIR's,
 * else public/wasm). profileDir: a Chromium profile kept between calls (a returning visitor): the WASM files
 * are then served as the product serves them (no-cache with an ETag, 304 when unchanged), so Chromium may
 * use its code cache for them.
 * args: more Chromium switches for a kept profile (after DUET_BENCH_CHROMIUM_ARGS's).
 */
export async function withSolverPage(input, pageJs, fn, { wasmDir, profileDir, args = [] } = {}) {
  const scene = Buffer.from(input instanceof Uint8Array ? input : encodeSolverInput(input));
  const server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://x').pathname;
    const headers = {
      'Cross-Origin-Opener-Policy': 'same-origin',
      'Cross-Origin-Embedder-Policy': 'require-corp',
      'Cache-Control': 'no-store',
    };
    const send = (type, body) => {
      res.writeHead(200, { ...headers, 'Content-Type': type });
      res.end(body);
    };
    if (url === '/') return send('text/html', '<script type="module" src="/page.js"></script>');
    if (url === '/page.js') return send('text/javascript', pageJs);
    if (url === '/scene.bin') return send('application/octet-stream', scene);
    let file = null;
    if (url.startsWith('/wasm/')) file = path.join(wasmRoot(wasmDir), url);
    else if (url.startsWith('/src/')) file = path.join(repoRoot, 'web', url);
    else if (url.startsWith('/core/') || url.startsWith('/bench/')) file = path.join(repoRoot, url);
    if (!file || !fs.existsSync(file)) {
      res.writeHead(404, headers);
      res.end();
      return;
    }
    if (profileDir && url.startsWith('/wasm/')) {
      const stat = fs.statSync(file);
      const etag = `"${stat.size}-${stat.mtimeMs}"`;
      Object.assign(headers, { 'Cache-Control': NO_CACHE, ETag: etag });
      if (req.headers['if-none-match'] === etag) {
        res.writeHead(304, headers);
        res.end();
        return;
      }
    }
    send(TYPES[path.extname(file)] || 'application/octet-stream', fs.readFileSync(file));
  });
  // a returning visitor comes back to the same origin: the code cache is keyed by the WASM file's URL
  await new Promise((r) => server.listen(profileDir ? PROFILE_PORT : 0, '127.0.0.1', r));
  // a persistent context is its browser: Playwright gives no Browser object for it
  const context = profileDir
    ? await chromium.launchPersistentContext(profileDir, {
        executablePath: CHROMIUM_PATH,
        args: [...CHROMIUM_ARGS, ...EXTRA, ...args],
      })
    : null;
  const browser = context ? null : await launchBrowser();
  try {
    const page = context ? context.pages()[0] || (await context.newPage()) : await browser.newPage();
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    await page.waitForFunction(() => window.pageReady === true);
    return await fn(page, browser ?? context);
  } finally {
    await (browser ?? context).close();
    server.close();
  }
}

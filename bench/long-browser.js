// Times a long take in headless Chromium as the editor's solver worker sees it: the solver input
// is sent to the worker (setScene: preprocessing), solved once (cold), then the scale changes
// with the playhead in the middle of the take; the page records when the playhead's frame
// first shows a preview and a solved window, and when the whole take is done. Chromium's
// memory (the proportional set size of every process of the browser) is sampled while it runs.
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { chromium } from 'playwright-core';
import { repoRoot } from '../tests/data-dir.js';
import { encodeSolverInput } from '../core/solver/solver-input.js';

const TYPES = { '.js': 'text/javascript', '.mjs': 'text/javascript', '.wasm': 'application/wasm' };
const PAGE_JS = `
import { createSolverClient } from '/src/solver/solver-client.js';
import { settingsText } from '/core/solver/solver-input.js';
window.time = async (settings, playhead) => {
  const client = createSolverClient();
  const info = await client.ready;
  const bytes = new Uint8Array(await (await fetch('/scene.bin')).arrayBuffer());
  const tp = performance.now();
  const scene = await client.request('setScene', { scene: bytes }, [bytes.buffer]);
  const setSceneMs = performance.now() - tp;
  const run = (scale, job) => new Promise((resolve) => {
    const t = {};
    const t0 = performance.now();
    const off = client.onSolveEvent((m) => {
      if (m.job !== job) return;
      const ms = performance.now() - t0;
      // a window's event holds its in-betweens; the keyframes either side are its too
      const covers = m.first - (m.event === 'window' ? 1 : 0) <= playhead && playhead <= m.last + (m.event === 'window' ? 1 : 0);
      if ((m.event === 'preview' || (m.event === 'lv0' && m.positions)) && t.previewMs === undefined && (covers || m.event === 'lv0')) t.previewMs = ms;
      if (m.event === 'window' && covers && t.windowMs === undefined) t.windowMs = ms;
      if (m.event === 'window' && t.firstWindowMs === undefined) t.firstWindowMs = ms;
      if (m.event === 'done') { t.doneMs = ms; t.report = m.report; off(); resolve(t); }
      if (m.event === 'error') { off(); resolve({ error: m.message }); }
    });
    client.request('solve', { job, settings: settingsText({ ...settings, scale, threads: info.poolSize }), playhead });
  });
  const cold = await run([1.05, 0.95], 1);
  const warm = await run([1.1, 0.9], 2);
  client.dispose();
  return { setSceneMs, preprocessMs: scene.preprocessMs, frames: scene.frames, cold, warm, threads: info.poolSize };
};
window.pageReady = true;
`;

/**
 * Memory (MiB) of this process's descendants (the browser's processes): the sum of their
 * proportional set sizes (Linux /proc/PID/smaps_rollup), so pages the processes share (the
 * browser's own code) count once, not once per process as a sum of RSS would.
 */
function treeRssMiB(rootPid = process.pid) {
  const out = execFileSync('ps', ['-e', '-o', 'pid=,ppid='], { encoding: 'utf8' });
  const rows = out
    .trim()
    .split('\n')
    .map((l) => l.trim().split(/\s+/).map(Number));
  const kids = new Map();
  for (const [pid, ppid] of rows) {
    if (!kids.has(ppid)) kids.set(ppid, []);
    kids.get(ppid).push(pid);
  }
  let kib = 0;
  const stack = [...(kids.get(rootPid) || [])];
  while (stack.length) {
    const p = stack.pop();
    try {
      const m = /^Pss:\s+(\d+) kB/m.exec(fs.readFileSync(`/proc/${p}/smaps_rollup`, 'utf8'));
      if (m) kib += Number(m[1]);
    } catch {
      /* the process has ended */
    }
    stack.push(...(kids.get(p) || []));
  }
  return kib / 1024;
}

export async function longBrowserTiming(input, settings, playhead) {
  const scene = Buffer.from(encodeSolverInput(input));
  const server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://x').pathname;
    const headers = {
      'Cross-Origin-Opener-Policy': 'same-origin',
      'Cross-Origin-Embedder-Policy': 'require-corp',
      'Cache-Control': 'no-store',
    };
    if (url === '/') {
      res.writeHead(200, { ...headers, 'Content-Type': 'text/html' });
      res.end('<script type="module" src="/page.js"></script>');
      return;
    }
    if (url === '/page.js') {
      res.writeHead(200, { ...headers, 'Content-Type': 'text/javascript' });
      res.end(PAGE_JS);
      return;
    }
    if (url === '/scene.bin') {
      res.writeHead(200, { ...headers, 'Content-Type': 'application/octet-stream' });
      res.end(scene);
      return;
    }
    let file = null;
    if (url.startsWith('/wasm/'))
      file = path.join(
        process.env.DUET_WASM_DIR ? path.dirname(process.env.DUET_WASM_DIR) : path.join(repoRoot, 'public'),
        url,
      );
    else if (url.startsWith('/src/')) file = path.join(repoRoot, 'web', url);
    else if (url.startsWith('/core/')) file = path.join(repoRoot, url);
    if (!file || !fs.existsSync(file)) {
      res.writeHead(404, headers);
      res.end();
      return;
    }
    res.writeHead(200, { ...headers, 'Content-Type': TYPES[path.extname(file)] || 'application/octet-stream' });
    res.end(fs.readFileSync(file));
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  const browser = await chromium.launch({
    executablePath: process.env.CHROMIUM_PATH || '/usr/bin/chromium',
    headless: true,
    args: [
      '--no-sandbox',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
      '--no-first-run',
    ],
  });
  let peakMiB = 0;
  const sampler = setInterval(() => {
    try {
      peakMiB = Math.max(peakMiB, treeRssMiB());
    } catch {
      /* ps failed */
    }
  }, 100);
  try {
    const page = await browser.newPage();
    await page.goto(`http://127.0.0.1:${server.address().port}/`);
    await page.waitForFunction(() => window.pageReady === true);
    const idleMiB = treeRssMiB();
    const t = await page.evaluate(([s, p]) => window.time(s, p), [settings, playhead]);
    if (t.cold.error || t.warm.error) throw new Error(t.cold.error || t.warm.error);
    peakMiB = Math.max(peakMiB, treeRssMiB());
    return { ...t, peakMiB, idleMiB };
  } finally {
    clearInterval(sampler);
    await browser.close();
    server.close();
  }
}

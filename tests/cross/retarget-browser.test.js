// On-the-fly retargeting in Chromium: the solver worker (web/src/solver, over core/solver) preprocesses a CMU
// take, solves MR with the live stream (Lv0 preview, then windows), restarts on a new setting
// (the old run is cancelled), and solves the window under the playhead first after a seek.
// Results equal the same module's in Node. Prints the timings it saw (not asserted: the
// machine is shared). Needs `node scripts/build.mjs` and Debian's chromium.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { after, before, test } from 'node:test';
import { launchBrowser } from '../e2e/helpers/browser.js';
import { cmuTakes, repoRoot } from '../data-dir.js';
import { loadScene } from '../../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../../core/solver/solver-input.js';
import { createWasmSolver } from '../../core/solver/wasm-engine.js';
import { disposeDuetModule, loadDuetModule } from '../../core/solver/wasm-module.js';

const TYPES = {
  '.js': 'text/javascript',
  '.mjs': 'text/javascript',
  '.wasm': 'application/wasm',
  '.bvh': 'text/plain',
};
const [A, B] = cmuTakes().find((t) => t[0].includes('22_17')) ?? cmuTakes()[0];

const PAGE_JS = `
import { createSolverClient } from '/src/solver/solver-client.js';
import { createRetargetSession } from '/core/solver/retarget-session.js';
import { parseBVH } from '/core/formats/bvh.js';
import { makeScene } from '/core/scene/scene.js';
window.setup = async (files) => {
  const chars = [];
  for (const f of files) chars.push(parseBVH(await (await fetch('/data/' + f)).text(), { file: f }));
  window.client = createSolverClient();
  const info = await client.ready;
  window.session = createRetargetSession(client);
  const t0 = performance.now();
  const s = await session.setScene(makeScene(chars), { fps: 30 });
  const setSceneMs = performance.now() - t0;
  return { info, frames: s.frames, vertices: s.vertices, preprocessMs: s.preprocessMs, setSceneMs };
};
window.solveOnce = async (settings, seekTo) => {
  const order = [];
  const off = session.onChange((live) => { order.push(Array.from(live.windowState).join('')); });
  const t0 = performance.now();
  const job = session.solve(settings, { playhead: 0 });
  if (seekTo !== undefined) await session.seek(seekTo);
  const report = await job.done;
  off();
  const live = session.live;
  const positions = Array.from(live.positions);
  return { ms: performance.now() - t0, timing: live.timing, windows: live.windows, order, report, positions };
};
window.restart = async (a, b) => {
  const first = session.solve(a);
  const second = session.solve(b);
  const [r1, r2] = await Promise.all([first.done, second.done]);
  return { firstReport: r1, secondBone: r2 && r2.metrics.boneErrorPct, positions: Array.from(session.live.positions) };
};
window.clickLatency = async (settings) => {
  const btn = document.createElement('button'); document.body.append(btn);
  const lat = [];
  btn.onclick = (e) => lat.push(performance.now() - e.timeStamp);
  const job = session.solve(settings);
  const clicks = setInterval(() => btn.click(), 20);
  await job.done;
  clearInterval(clicks);
  return lat;
};
window.pageReady = true;
`;

let server, base, browser, page;

before(async () => {
  server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://x').pathname;
    const isolated = !req.url.includes('plain=1') && !(req.headers.referer || '').includes('plain=1');
    const headers = {
      ...(isolated
        ? { 'Cross-Origin-Opener-Policy': 'same-origin', 'Cross-Origin-Embedder-Policy': 'require-corp' }
        : {}),
      'Cache-Control': 'no-store',
      'Content-Security-Policy': "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'",
    };
    if (url === '/' || url === '/page.js') {
      res.writeHead(200, { ...headers, 'Content-Type': url === '/' ? 'text/html' : 'text/javascript' });
      res.end(
        url === '/' ? '<!doctype html><meta charset="utf-8"><script type="module" src="/page.js"></script>' : PAGE_JS,
      );
      return;
    }
    let file = null;
    if (url.startsWith('/wasm/')) file = path.join(repoRoot, 'public', url);
    else if (url.startsWith('/src/')) file = path.join(repoRoot, 'web', url);
    else if (url.startsWith('/core/')) file = path.join(repoRoot, url);
    else if (url.startsWith('/data/')) file = [A, B].find((f) => path.basename(f) === path.basename(url)) ?? null;
    if (!file || !fs.existsSync(file)) {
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
  page = await browser.newPage();
  page.on('pageerror', (e) => console.error('page error:', e.message));
  await page.goto(base + '/');
  await page.waitForFunction(() => window.pageReady === true);
});

after(async () => {
  if (browser) await browser.close();
  if (server) server.close();
});

const SETTINGS = { method: 'mr', scale: [1.1, 0.9], lv0: 10, lv1: 5 };

/** The same take solved by the same module in Node, on one thread: { positions, report }. */
async function solveInNode(settings) {
  const input = buildSolverInput(await loadScene([A, B]), { fps: 30 });
  const module = await loadDuetModule({ poolSize: 2 });
  try {
    const solver = createWasmSolver(module, encodeSolverInput(input));
    const out = solver.run(settingsText({ ...settings, threads: 1 }));
    solver.dispose();
    return out;
  } finally {
    disposeDuetModule(module);
  }
}

/** The largest |a[i] - b[i]| (metres). */
function worstDifference(a, b) {
  let worst = 0;
  for (let i = 0; i < a.length; i++) worst = Math.max(worst, Math.abs(a[i] - b[i]));
  return worst;
}

test('the browser streams Lv0 then every window, and ends where Node ends', async () => {
  const info = await page.evaluate((f) => window.setup(f), [path.basename(A), path.basename(B)]);
  assert.ok(info.info.crossOriginIsolated);
  assert.ok(info.frames > 60);
  const r = await page.evaluate((s) => window.solveOnce(s), SETTINGS);
  assert.ok(r.report, 'the run finished');
  assert.ok(r.windows.length >= 5);
  assert.ok(r.timing.lv0Ms !== null && r.timing.firstWindowMs !== null && r.timing.lv0Ms <= r.timing.firstWindowMs);
  // the stream: windows go from pending to solved, never back
  const last = r.order[r.order.length - 1];
  assert.equal(last, '2'.repeat(r.windows.length));
  assert.ok(
    r.order.some((o) => o.includes('1')),
    'windows are seen being solved (state 1) before they are done',
  );
  console.log(
    `browser: ${info.frames} frames, preprocess ${info.preprocessMs.toFixed(0)} ms, ` +
      `Lv0 at ${r.timing.lv0Ms.toFixed(0)} ms, first window ${r.timing.firstWindowMs.toFixed(0)} ms, ` +
      `done ${r.timing.doneMs.toFixed(0)} ms (${(info.frames / 30 / (r.timing.doneMs / 1000)).toFixed(1)} clip s ` +
      `per wall s), threads ${info.info.poolSize}`,
  );
  const out = await solveInNode(SETTINGS);
  const worst = worstDifference(out.positions, r.positions);
  assert.ok(worst < 1e-6, `browser and Node differ by ${worst} m`);
  assert.ok(Math.abs(out.report.metrics.boneErrorPct - r.report.metrics.boneErrorPct) < 1e-9);
});

test('frames revised after their windows were sent (the separation pass) reach the page with done', async () => {
  // both performers 1.3x: the arm wrestle's capsules overlap after Lv1 and the pass re-solves those
  // frames (rig solves run it by default; the polish revises windows the same way)
  const settings = { ...SETTINGS, scale: [1.3, 1.3], separationIterations: 10 };
  const r = await page.evaluate((s) => window.solveOnce(s), settings);
  assert.ok(r.report.separation.runs > 0, 'the pass revised frames');
  const worst = worstDifference((await solveInNode(settings)).positions, r.positions);
  assert.ok(worst < 1e-6, `the page's positions and Node's differ by ${worst} m`);
});

test('a new setting cancels the run in flight and the new one completes', async () => {
  const r = await page.evaluate((s) => window.restart({ ...s, scale: [1.2, 0.8], lv1: 30 }, s), SETTINGS);
  assert.equal(r.firstReport, null, 'the first run was cancelled');
  assert.ok(r.secondBone > 0 && r.secondBone < 1);
});

test('after a seek the window under the playhead is solved next', async () => {
  const r = await page.evaluate((s) => window.solveOnce({ ...s, lv1: 20 }, 150), { ...SETTINGS, threads: 1 });
  const target =
    r.windows.findIndex(([k0, k1]) => 150 > k0 && 150 < k1) >= 0
      ? r.windows.findIndex(([k0, k1]) => 150 > k0 && 150 < k1)
      : r.windows.findIndex(([, k1]) => k1 > 150);
  // the first snapshot where the target window is solved: few windows before it may be solved
  const snap = r.order.find((o) => o[target] === '2');
  const solvedBefore = [...snap].filter((c, i) => c === '2' && i < target).length;
  assert.ok(solvedBefore <= 2, `windows before the playhead solved first: ${solvedBefore} (${snap})`);
});

test('the page handles clicks while the solver works', async () => {
  const lat = await page.evaluate((s) => window.clickLatency(s), { ...SETTINGS, lv1: 20 });
  assert.ok(lat.length >= 3, `clicks handled during the solve: ${lat.length}`);
  const worst = Math.max(...lat);
  console.log(`click latency during a solve: worst ${worst.toFixed(1)} ms over ${lat.length} clicks`);
  assert.ok(worst < 100, `a click waited ${worst} ms`);
});

test('a page that is not cross-origin isolated gets a clear message, not a hang', async () => {
  const plain = await browser.newPage();
  await plain.goto(base + '/?plain=1');
  await plain.waitForFunction(() => window.pageReady === true);
  const r = await plain.evaluate(async () => {
    const { createSolverClient } = await import('/src/solver/solver-client.js');
    const client = createSolverClient();
    try {
      await client.ready;
      return { isolated: crossOriginIsolated, error: null };
    } catch (e) {
      return { isolated: crossOriginIsolated, error: e.message };
    }
  });
  await plain.close();
  assert.equal(r.isolated, false);
  assert.match(r.error, /cross-origin-isolated page \(COOP: same-origin, COEP: require-corp\)/);
});

test('SP runs through the same stream and ends with a report', async () => {
  const r = await page.evaluate(() => window.solveOnce({ method: 'sp', scale: [1.1, 0.9], spIterations: 3 }));
  assert.ok(r.report, 'SP finished');
  assert.equal(r.report.method, 'sp');
  assert.equal(r.report.stats.sp.length, 3);
});

test('a new scene cancels the run in flight', async () => {
  const r = await page.evaluate(
    async (files) => {
      const job = window.session.solve({ method: 'mr', scale: [1.2, 0.8], lv1: 40 });
      await job.started;
      const chars = [];
      for (const f of files)
        chars.push(
          (await import('/core/formats/bvh.js')).parseBVH(await (await fetch('/data/' + f)).text(), { file: f }),
        );
      const { makeScene } = await import('/core/scene/scene.js');
      const s = await window.session.setScene(makeScene(chars), { fps: 30 });
      const report = await job.done;
      const again = await window.session.solve({ method: 'mr', scale: [1.1, 0.9] }).done;
      return { report, frames: s.frames, again: again && again.metrics.boneErrorPct };
    },
    [path.basename(A), path.basename(B)],
  );
  assert.equal(r.report, null, 'the old run ended as cancelled');
  assert.ok(r.frames > 0);
  assert.ok(r.again > 0, 'the new scene solves');
});

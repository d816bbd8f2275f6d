// node bench/edit-latency-editor.mjs [--baseline=DIR] [--drags=N] [--rounds=N]: the latency of a
// posture edit in the real editor (issue #14, part 2), headless Chromium, the editor's demo (one
// CMU pair). Playwright drags the left hand at frame 60 N times (press, four moves, release) and
// waits for each solve to end; the page (an init script, no change to the app) stamps each
// pointerup, each 'solve' posted to the solver worker, each solve event the worker sends back,
// and each frame the viewer draws (its rAF callback, with the time spent in WebGL buffer uploads).
// Per drag: release to the end of the first drawn frame that shows the re-solved hand (the
// first frame after the window under the playhead arrived whose drawn hand is the one drawn once
// the solve is over), with the breakdown: release to the solve posted (the page: React, any
// debounce), posted to the window's message back (the worker: messages, engine start, Lv0,
// the window), the message to the frame's start (the page: state, track), the frame itself
// (three.js render, SwiftShader: software WebGL) and its buffer uploads.
// --baseline=DIR: another build of the web app (e.g. main's build/web), run alternately.
// Needs build/web (node scripts/build.mjs --only=demo,web). Writes build/bench/edit-latency-editor.md.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { repoRoot } from '../tests/data-dir.js';
import { launchBrowser } from '../tests/e2e/helpers/browser.js';
import { waitSolved } from '../tests/e2e/helpers/editor.js';
import { buildApp } from '../server/app.js';
import { parseBVH } from '../core/formats/bvh.js';
import { tableHeader, tableRow } from './markdown.js';

const arg = (name, fallback) =>
  process.argv.find((a) => a.startsWith(`--${name}=`))?.slice(name.length + 3) ?? fallback;
const baseline = arg('baseline', null);
const drags = Number(arg('drags', 50));
const rounds = Number(arg('rounds', baseline ? 2 : 1));
const FRAME = 60;

// the page's stamps (runs before the app's scripts)
const INIT = () => {
  const lat = { ups: [], posts: [], events: [], frames: [], uploadMs: 0, hand: -1 };
  window.__lat = lat;
  addEventListener('pointerup', () => lat.ups.push(performance.now()), true);
  const post = Worker.prototype.postMessage;
  Worker.prototype.postMessage = function (m, t) {
    if (m?.type === 'solve') lat.posts.push({ job: m.job, t: performance.now() });
    return post.call(this, m, t);
  };
  const onmessage = Object.getOwnPropertyDescriptor(Worker.prototype, 'onmessage');
  Object.defineProperty(Worker.prototype, 'onmessage', {
    set(fn) {
      onmessage.set.call(this, (e) => {
        const m = e.data;
        if (m?.type === 'solveEvent') {
          const { job, event, first, last } = m;
          lat.events.push({ job, event, first, last, t: performance.now() });
        }
        return fn.call(this, e);
      });
    },
    get() {
      return onmessage.get.call(this);
    },
  });
  for (const Ctx of [WebGL2RenderingContext, WebGLRenderingContext])
    for (const name of ['bufferData', 'bufferSubData']) {
      const f = Ctx.prototype[name];
      Ctx.prototype[name] = function (...a) {
        const t0 = performance.now();
        const r = f.apply(this, a);
        lat.uploadMs += performance.now() - t0;
        return r;
      };
    }
  const raf = window.requestAnimationFrame.bind(window);
  window.requestAnimationFrame = (cb) =>
    raf((ts) => {
      const t0 = performance.now(),
        u0 = lat.uploadMs;
      const r0 = window.duetView?.renders?.() ?? 0;
      cb(ts);
      if ((window.duetView?.renders?.() ?? 0) > r0 && lat.hand >= 0) {
        const hand = window.duetView.jointPosition(0, lat.hand)?.shown ?? null;
        lat.frames.push({ t0, t1: performance.now(), uploadMs: lat.uploadMs - u0, hand });
      }
    });
};

const q = (xs, p) => {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor(p * s.length))];
};
const dist = (a, b) => Math.hypot(...a.map((v, k) => v - b[k]));

async function measure(staticDir) {
  const dataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-latency-'));
  const app = await buildApp({ dataDir, staticDir, logger: false, writeRateLimit: false });
  const address = await app.listen({ port: 0, host: '127.0.0.1' });
  const browser = await launchBrowser();
  try {
    const context = await browser.newContext({ viewport: { width: 1366, height: 768 } });
    await context.addInitScript(INIT);
    const page = await context.newPage();
    await page.goto(`${address}/`);
    await page.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 120_000 });
    const solved = () => waitSolved(page, 150_000, 20);
    await solved();
    await page.getByRole('slider', { name: 'Timeline' }).fill(String(FRAME));
    await page.locator(`.viewport[data-frame="${FRAME}"]`).waitFor();
    const joint = await handIndex(page);
    await page.evaluate((j) => (window.__lat.hand = j), joint);
    const canvas = page.locator('canvas.viewport-canvas');
    const box = await canvas.boundingBox();
    const project = () => page.evaluate((j) => window.duetView.projectJoint(0, j), joint);
    let p = await project();
    await page.mouse.move(box.x + p.x, box.y + p.y);
    await page.mouse.down();
    await page.mouse.up();
    await page.locator(`.viewport[data-selection="0:${joint}"]`).waitFor({ timeout: 5000 });
    const out = [];
    for (let i = 0; i < drags; i++) {
      p = await project();
      const x = box.x + p.x,
        y = box.y + p.y,
        s = i % 2 ? 1 : -1;
      await page.mouse.move(x, y);
      await page.mouse.down();
      for (let k = 1; k <= 4; k++) await page.mouse.move(x + 5 * s * k, y - 3 * s * k);
      await page.mouse.up();
      await solved();
      await page.waitForTimeout(150);
      const finalHand = await page.evaluate((j) => window.duetView.jointPosition(0, j).shown, joint);
      const lat = await page.evaluate(() => {
        const l = window.__lat;
        const r = { ups: l.ups, posts: l.posts, events: l.events, frames: l.frames };
        l.ups = [];
        l.posts = [];
        l.events = [];
        l.frames = [];
        return r;
      });
      out.push(oneDrag(lat, finalHand));
    }
    return out;
  } finally {
    await browser.close();
    await app.close();
    fs.rmSync(dataDir, { recursive: true, force: true });
  }
}

/** LeftHand's joint index in the demo's first character (the demo's BVH, as the test reads it). */
async function handIndex(page) {
  const manifest = await page.evaluate(() => fetch('/demo/scene.json').then((r) => r.json()));
  const text = await page.evaluate((f) => fetch(`/demo/${f}`).then((r) => r.text()), manifest.files[0]);
  return parseBVH(text, { file: manifest.files[0] }).joints.findIndex((j) => j.name === 'LeftHand');
}

function oneDrag({ ups, posts, events, frames }, finalHand) {
  const up = ups.at(-1);
  const post = posts.find((x) => x.t >= up);
  if (!post) return { error: 'no solve after the release' };
  const mine = events.filter((e) => e.job === post.job);
  const win = mine.find((e) => e.event === 'window' && e.first - 1 <= FRAME && FRAME <= e.last + 1);
  if (!win) return { error: 'no window under the playhead' };
  const frame = frames.find((f) => f.t0 >= win.t && f.hand && dist(f.hand, finalHand) < 1e-4);
  if (!frame) return { error: 'no frame showed the solved hand' };
  return {
    totalMs: frame.t1 - up,
    pageMs: post.t - up,
    workerMs: win.t - post.t,
    toFrameMs: frame.t0 - win.t,
    frameMs: frame.t1 - frame.t0,
    uploadMs: frame.uploadMs,
  };
}

const variants = baseline
  ? [
      ['before', path.resolve(baseline)],
      ['after', path.join(repoRoot, 'build/web')],
    ]
  : [['', path.join(repoRoot, 'build/web')]];
const results = new Map(variants.map(([name]) => [name, []]));
for (let round = 0; round < rounds; round++)
  for (const [name, dir] of variants) results.get(name).push(...(await measure(dir)));

const f1 = (x) => (x === undefined || Number.isNaN(x) ? '-' : x.toFixed(1));
const lines = [
  `# Duet: edit latency in the editor (headless Chromium, SwiftShader)\n`,
  `${new Date().toISOString().slice(0, 16)}Z, ${os.availableParallelism()} cores, ` +
    `load average ${os.loadavg()[0].toFixed(1)}; the editor's demo, the left hand dragged at frame ${FRAME}, ` +
    `${drags} drags x ${rounds} round(s)${baseline ? ', before and after alternated' : ''}.\n`,
  tableHeader([
    'build',
    'drags (failed)',
    'release to frame: median ms',
    'p95 ms',
    'max ms',
    'release to solve posted',
    'worker (posted to window back)',
    'window to frame start',
    'frame (render)',
    'of it buffer uploads',
  ]),
];
for (const [name, rows] of results) {
  const ok = rows.filter((r) => !r.error);
  const med = (k) =>
    f1(
      q(
        ok.map((r) => r[k]),
        0.5,
      ),
    );
  const totals = ok.map((r) => r.totalMs);
  lines.push(
    tableRow([
      name,
      `${ok.length} (${rows.length - ok.length})`,
      f1(q(totals, 0.5)),
      f1(q(totals, 0.95)),
      f1(Math.max(...totals)),
      med('pageMs'),
      med('workerMs'),
      med('toFrameMs'),
      med('frameMs'),
      med('uploadMs'),
    ]),
  );
  for (const e of new Set(rows.filter((r) => r.error).map((r) => r.error))) lines.push(`\n${name}: ${e}`);
}
lines.push('\nThe breakdown columns are medians of each step (they need not add up to the median total).');
console.log(lines.join('\n'));
fs.mkdirSync(path.join(repoRoot, 'build/bench'), { recursive: true });
fs.writeFileSync(path.join(repoRoot, 'build/bench/edit-latency-editor.md'), lines.join('\n') + '\n');

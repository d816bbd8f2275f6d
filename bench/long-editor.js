// A long take in the editor as a user has it (issue 14): the built page (build/web on the real
// server, or another build folder through vite preview), both files through "Open clips", then the
// solve, "Export BVH" (two downloads) and "Export glTF" (one). The page's main thread is watched
// with a PerformanceObserver for long tasks (over 50 ms: Chromium's 'longtask' entries), per phase:
// The files are given once the demo's characters have been drawn (their first frame links three's shaders).
//   open    the files given -> the take on the timeline, and two seconds more (what the opening set
//           off on the main thread: naive view, figures; the solve has started by then)
//   solve   from there until the solve is done
//   bvh     the click on Export BVH -> both files downloaded
//   gltf    the click on Export glTF -> the .glb downloaded
// editorTiming(url, files, frames, { exports, profile }) -> { openMs, solveMs, bvhMs, gltfMs,
//   phases: { open|solve|bvh|gltf: { longestTaskMs, longTasksMs (their sum), count } }, stretches? }
// profile: a CDP CPU profile of the whole run, its busy stretches over 200 ms with the functions
// that ran in them (profile-tasks.js; build with --minify false for names).
import path from 'node:path';
import { startServer } from '../tests/e2e/helpers/server.js';
import { launchBrowser, openPage } from '../tests/e2e/helpers/browser.js';
import { busyStretches, startProfile } from './profile-tasks.js';

const LONG_MS = 600_000;

function watchLongTasks() {
  window.duetLongTasks = [];
  new PerformanceObserver((list) => {
    for (const e of list.getEntries()) window.duetLongTasks.push({ at: e.startTime, ms: e.duration });
  }).observe({ type: 'longtask', buffered: false });
}

function summary(tasks) {
  return {
    longestTaskMs: Math.max(0, ...tasks.map((x) => x.ms)),
    longTasksMs: tasks.reduce((n, x) => n + x.ms, 0),
    count: tasks.length,
  };
}

/** Clicks `button` and waits for `n` downloads; -> ms. */
async function exportTiming(page, button, n) {
  let got = 0;
  const done = new Promise((resolve) => {
    page.on('download', () => {
      got += 1;
      if (got === n) resolve();
    });
  });
  const t0 = Date.now();
  await page.getByRole('button', { name: button }).click();
  const late = new Promise((_, rej) =>
    setTimeout(() => rej(new Error(`${button}: ${got} of ${n} downloads`)), LONG_MS),
  );
  try {
    await Promise.race([done, late]);
  } finally {
    page.removeAllListeners('download');
  }
  return Date.now() - t0;
}

export async function editorTiming(url, files, frames, { exports = true, profile = false } = {}) {
  const browser = await launchBrowser();
  try {
    const { page } = await openPage(browser, `${url}/`);
    await page.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 120_000 });
    // the demo drawn first, as a user sees it before opening a file: its first frames link three's
    // shader programs (seconds under SwiftShader), which is not the opening's work; the stage is drawn
    // before the characters (seconds apart on a busy machine), so a frame with them is waited for
    await page.waitForFunction(() => window.duetView?.info().characters > 0, null, { timeout: 120_000, polling: 100 });
    const drawn = await page.evaluate(() => window.duetView.renders());
    await page.waitForFunction((n) => window.duetView.renders() > n, drawn, { timeout: 120_000, polling: 100 });
    await page.waitForTimeout(1000);
    await page.evaluate(watchLongTasks);
    const profiler = profile ? await startProfile(page) : null;
    const marks = [await page.evaluate(() => performance.now())];
    const mark = async () => marks.push(await page.evaluate(() => performance.now()));
    const out = {};
    const t0 = Date.now();
    await page.getByLabel('Open clips').setInputFiles(files);
    await page.locator('.scene-title', { hasText: path.basename(files[1]) }).waitFor({ timeout: LONG_MS });
    await page.waitForFunction(
      (last) => Number(document.querySelector('[aria-label="Timeline"]')?.getAttribute('max')) === last,
      frames - 1,
      { timeout: LONG_MS, polling: 100 },
    );
    out.openMs = Date.now() - t0;
    await page.waitForTimeout(2000);
    await mark();
    const t1 = Date.now();
    await page.waitForFunction(() => document.querySelector('.app')?.dataset.solvePhase === 'done', null, {
      timeout: LONG_MS,
      polling: 250,
    });
    out.solveMs = Date.now() - t1;
    await mark();
    if (exports) {
      out.bvhMs = await exportTiming(page, 'Export BVH', 2);
      await page.waitForTimeout(500);
      await mark();
      out.gltfMs = await exportTiming(page, 'Export glTF', 1);
      await page.waitForTimeout(500);
      await mark();
    }
    const tasks = await page.evaluate(() => window.duetLongTasks);
    const names = ['open', 'solve', 'bvh', 'gltf'];
    out.phases = {};
    for (let i = 0; i + 1 < marks.length; i++)
      out.phases[names[i]] = summary(tasks.filter((x) => x.at >= marks[i] && x.at < marks[i + 1]));
    if (profiler) out.stretches = busyStretches(await profiler.stop(), { minMs: 200 });
    return out;
  } finally {
    await browser.close();
  }
}

/** The page on the real server (build/web). Returns the figures of editorTiming. */
export async function editorOpenTiming(files, frames, options) {
  const server = await startServer();
  try {
    return await editorTiming(server.url, files, frames, options);
  } finally {
    await server.stop();
  }
}

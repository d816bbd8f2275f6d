// End-to-end: a long generated take in the editor (issue #14). The take is made at test time by
// scripts/make-long-take.mjs (CMU 22/23 takes with blended seams, 120 fps) into a temporary folder
// and removed afterwards; DUET_E2E_LONG_SECONDS sets its length (default 180 s, so the suite stays
// short; 600 is the 10 minutes, about 9 minutes of test time under load). Both files open
// through "Open clips" and are read in the solver worker with the progress bar moving; the take
// solves, the playhead goes to the last frame, which shows solved, and "Export BVH" fits and writes
// both files in the worker, again with the bar moving, and so does "Export glTF" (its own worker).
// The bar's steps are recorded in the page as they are drawn: a page frozen by the read or the
// export would draw none between 0 and 100 %. The main thread's longest tasks are reported
// (diagnostics, not asserted: timing belongs to the benchmarks).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { startServer, REPO_ROOT } from './helpers/server.js';
import { launchBrowser, openPage } from './helpers/browser.js';
import { downloadsOf, recordCanvasSizes } from './helpers/editor.js';
import { parseBVH } from '../../core/formats/bvh.js';

const SECONDS = Number(process.env.DUET_E2E_LONG_SECONDS || 180);
const SOLVE_MS = Math.max(120_000, SECONDS * 1000); // a 10-minute take solves in 1.5-3 min here
let server, browser, page, errors, dir, files;

/** The progress bar's { label, value } steps and the main thread's long tasks, recorded in the page. */
function recordProgress() {
  window.duetBars = [];
  window.duetLongTasks = [];
  const seen = new Set();
  window.duetTasks = []; // { label, at }: the task under way (shown or still within the bar's delay)
  const look = () => {
    const task = document.querySelector('[data-testid="progress"]')?.getAttribute('aria-label');
    const label = task ?? document.querySelector('.progress[data-waiting]')?.dataset.waiting ?? null;
    if (window.duetTasks.at(-1)?.label !== label) window.duetTasks.push({ label, at: performance.now() });
    const bar = document.querySelector('[data-testid="progress"]');
    if (!bar) return;
    const step = `${bar.getAttribute('aria-label')}|${bar.getAttribute('aria-valuenow')}`;
    if (seen.has(step)) return;
    seen.add(step);
    window.duetBars.push({
      label: bar.getAttribute('aria-label'),
      value: Number(bar.getAttribute('aria-valuenow')),
      at: performance.now(),
    });
  };
  // when the task `label` ended: the first other task (or none) after its last sight, or now
  window.duetTaskEnd = (l) => {
    const i = window.duetTasks.findLastIndex((x) => x.label === l);
    return window.duetTasks.slice(i + 1).find((x) => x.label !== l)?.at ?? performance.now();
  };
  new MutationObserver(look).observe(document.body, { subtree: true, childList: true, attributes: true });
  new PerformanceObserver((list) => {
    for (const e of list.getEntries()) window.duetLongTasks.push({ at: e.startTime, ms: e.duration });
  }).observe({ type: 'longtask', buffered: false });
}

const bars = (label) => page.evaluate((l) => window.duetBars.filter((b) => b.label === l), label);
/** How long the task `label` was under way (ms), from its first sight to its end (duetTaskEnd). */
const taskMs = (label) =>
  page.evaluate((l) => {
    const start = window.duetTasks.find((x) => x.label === l);
    return start ? window.duetTaskEnd(l) - start.at : 0;
  }, label);
// the bar shows work that has lasted longer than this (web/src/ui/ProgressBar.jsx), and two steps
// need some time after it
const BAR_DUE_MS = 1000;
// A bar up this long has been sent several steps (the BVH reader reports every 4,096 frames, five
// or six times a file of this take): one step drawn in that time is a page that did not draw.
// Shorter, a busy host's scheduling can fold the steps into one frame.
const BAR_MOVES_MS = 1500;
/** How long the bar was shown for the task `label` (ms): from its first step to the task's end (duetTaskEnd). */
const barShownMs = (label) =>
  page.evaluate((l) => {
    const first = window.duetBars.find((b) => b.label === l);
    return first ? window.duetTaskEnd(l) - first.at : 0;
  }, label);
const longestTask = (from) =>
  page.evaluate((t) => Math.max(0, ...window.duetLongTasks.filter((x) => x.at >= t).map((x) => x.ms)), from);
const now = () => page.evaluate(() => performance.now());

before(async () => {
  dir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-long-e2e-'));
  const t0 = Date.now();
  execFileSync(
    process.execPath,
    [path.join(REPO_ROOT, 'scripts/make-long-take.mjs'), '--seconds', String(SECONDS), '--out', dir],
    {
      stdio: 'ignore',
    },
  );
  files = ['22', '23'].map((s) => path.join(dir, `long-${SECONDS}s-${s}.bvh`));
  console.log(`# generated ${SECONDS} s take in ${Date.now() - t0} ms: ${files.map((f) => fs.statSync(f).size)} bytes`);
  server = await startServer();
  browser = await launchBrowser();
  ({ page, errors } = await openPage(browser, `${server.url}/`));
  await page.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 60_000 });
  // the demo's own solve done first: the read is measured against the page, not against it
  await page.waitForFunction(() => document.querySelector('.app')?.dataset.solvePhase === 'done', null, {
    timeout: 120_000,
    polling: 250,
  });
  await page.evaluate(recordProgress);
});

after(async () => {
  await browser?.close();
  await server?.stop();
  if (dir) fs.rmSync(dir, { recursive: true, force: true });
});

test(
  `a ${SECONDS} s take opens with a progress bar, solves, scrubs to its end and exports`,
  {
    timeout: 4 * SOLVE_MS,
  },
  async (t) => {
    // load: read in the solver worker, the bar moving
    const t0 = Date.now(),
      p0 = await now();
    await page.getByLabel('Open clips').setInputFiles(files);
    await page.locator('.scene-title', { hasText: path.basename(files[1]) }).waitFor({ timeout: 120_000 });
    // the solver input of a long take is built in a worker: the timeline shows the take once it is there
    await page.waitForFunction(
      (n) => Number(document.querySelector('[aria-label="Timeline"]')?.getAttribute('max')) === n - 1,
      SECONDS * 30,
      { timeout: 120_000, polling: 100 },
    );
    const loadMs = Date.now() - t0;
    const reading = await bars('Reading 2 files');
    t.diagnostic(`opened in ${loadMs} ms; bar steps ${reading.map((b) => b.value).join(' ')}; longest main-thread task
    ${Math.round(await longestTask(p0))} ms`);
    const readMs = await taskMs('Reading 2 files'),
      shownMs = await barShownMs('Reading 2 files');
    t.diagnostic(`read ${Math.round(readMs)} ms, the bar shown ${Math.round(shownMs)} ms of it`);
    assert.ok(readMs > 0, 'the read was under way as a task of the bar');
    if (readMs > BAR_DUE_MS) {
      const values = reading.map((b) => b.value);
      assert.ok(
        values.some((v) => v > 0 && v < 100),
        `a step between 0 and 100 % (${values})`,
      );
      if (shownMs > BAR_MOVES_MS)
        assert.ok(reading.length >= 2, `the bar, up ${Math.round(shownMs)} ms, drew two or more steps (${values})`);
      assert.deepEqual(
        values,
        [...values].sort((a, b) => a - b),
        'the bar only moves forward',
      );
    } else t.diagnostic(`read in ${Math.round(readMs)} ms: too short for the bar to show (by design)`);

    // solve
    const last = Number(await page.getByRole('slider', { name: 'Timeline' }).getAttribute('max'));
    assert.equal(last + 1, SECONDS * 30, 'the take is solved at 30 fps');
    await page.waitForFunction(() => document.querySelector('.app')?.dataset.solvePhase === 'done', null, {
      timeout: SOLVE_MS,
      polling: 250,
    });
    const solveMs = Date.now() - t0 - loadMs;
    t.diagnostic(`solved ${solveMs} ms after it opened`);
    const track = page.getByTestId('window-track');
    assert.equal(await track.getAttribute('data-solved'), await track.getAttribute('data-windows'), 'every window');

    // scrub to the end: the last frame is drawn and solved
    await page.getByRole('slider', { name: 'Timeline' }).focus();
    await page.keyboard.press('End');
    await page.locator(`.viewport[data-frame="${last}"]`).waitFor({ timeout: 10_000 });
    assert.match(await page.locator('.frame-badge').innerText(), /Solved/);

    // export: fitted and written in the worker, the bar moving, one file per performer; the bar
    // hangs over the workspace, so the view keeps its size while it shows
    const canvasSizes = await recordCanvasSizes(page);
    const t1 = Date.now(),
      p1 = await now();
    const downloads = await downloadsOf(page, 'Export BVH', 2, 2 * SOLVE_MS);
    const exportMs = Date.now() - t1;
    const exporting = await bars('Exporting BVH');
    t.diagnostic(`exported in ${exportMs} ms; bar steps ${exporting.map((b) => b.value).join(' ')}; longest
    main-thread task ${Math.round(await longestTask(p1))} ms`);
    const moved = (list) => list.filter((b) => b.value > 0 && b.value < 100).length >= 2;
    if ((await taskMs('Exporting BVH')) > BAR_DUE_MS) assert.ok(moved(exporting), 'the export bar moved');
    const sizes = await canvasSizes();
    assert.equal(sizes.length, 1, `the view kept its size under the bar (${sizes.join(', ')})`);
    assert.deepEqual(downloads.map((d) => d.suggestedFilename()).sort(), [
      `long-${SECONDS}s-22_retargeted.bvh`,
      `long-${SECONDS}s-23_retargeted.bvh`,
    ]);
    // at scale 1 the export is the input, frame for frame to the end (issue #13: within 1 mm)
    for (const d of downloads) {
      const i = d.suggestedFilename().includes('-22_') ? 0 : 1;
      const out = parseBVH(fs.readFileSync(await d.path(), 'utf8'), { file: d.suggestedFilename() });
      const ref = parseBVH(fs.readFileSync(files[i], 'utf8'), { file: path.basename(files[i]) });
      assert.equal(out.frameCount, ref.frameCount, `${d.suggestedFilename()}: every capture frame`);
      let worst = 0;
      for (let f = 0; f < out.frameCount; f += 997) {
        for (let k = 0; k < 3; k++) {
          const a = out.motion[f * out.channelCount + k],
            b = ref.motion[f * ref.channelCount + k];
          worst = Math.max(worst, Math.abs(a - b) * ref.unitMeters);
        }
      }
      t.diagnostic(`${d.suggestedFilename()}: root position off the input by at most ${(worst * 1000).toFixed(3)} mm`);
      assert.ok(worst < 0.001, `${d.suggestedFilename()}: the root follows the input (${worst} m)`);
    }

    // glTF: fitted and made in a worker of its own (gltf.worker.js), the bar moving, one .glb
    const t2 = Date.now(),
      p2 = await now();
    const [glb] = await Promise.all([
      page.waitForEvent('download', { timeout: 2 * SOLVE_MS }),
      page.getByRole('button', { name: 'Export glTF' }).click(),
    ]);
    const gltfMs = Date.now() - t2;
    const gltfBars = await bars('Exporting glTF');
    t.diagnostic(`glTF exported in ${gltfMs} ms; bar steps ${gltfBars.map((b) => b.value).join(' ')}; longest
    main-thread task ${Math.round(await longestTask(p2))} ms`);
    if ((await taskMs('Exporting glTF')) > BAR_DUE_MS) assert.ok(moved(gltfBars), 'the glTF export bar moved');
    assert.equal(glb.suggestedFilename(), `long-${SECONDS}s-22-long-${SECONDS}s-23_retargeted.glb`);
    const buf = fs.readFileSync(await glb.path());
    assert.equal(buf.subarray(0, 4).toString('latin1'), 'glTF');
    const gltf = JSON.parse(buf.subarray(20, 20 + buf.readUInt32LE(12)).toString('utf8'));
    assert.equal(gltf.animations.length, 1);
    const input = gltf.accessors[gltf.animations[0].samplers[0].input];
    assert.equal(input.count, SECONDS * 120, 'a key at every capture frame');
    // the file's own frame time (CMU's 0.0083333 s, not 1/120: 2.4 ms apart at the 10-minute take's end)
    const head = Buffer.alloc(1 << 16);
    const fd = fs.openSync(files[0], 'r');
    fs.readSync(fd, head, 0, head.length, 0);
    fs.closeSync(fd);
    const frameTime = Number(/Frame Time:\s*([\d.eE+-]+)/.exec(head.toString('latin1'))[1]);
    assert.ok(
      Math.abs(input.max[0] - (SECONDS * 120 - 1) * frameTime) < 1e-3,
      `the clip ends at the take's end (${input.max}, frame time ${frameTime} s)`,
    );
    assert.deepEqual(errors, []);
  },
);

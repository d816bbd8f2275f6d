#!/usr/bin/env node
// Playback frame rate in headless Chromium (software WebGL), on the editor as served: the demo
// (CMU 22/23 #17, the arm wrestle: 6.9 s, 208 solver frames, the longest pair in the CMU folder),
// solved at its opening scales. Three phases of PHASE_S seconds each: paused, playing, and
// playing while a solve runs (a scale change re-solves). For each: frames the viewer drew per
// second, playback frames shown per second, requestAnimationFrame callbacks per second, and the
// main thread's task time (Chrome's Performance.getMetrics TaskDuration) per second and per
// drawn frame; playing minus paused is what playback costs. Prints a table; `--json` the figures.
//   node bench/playback.mjs [--seconds 5] [--json]       (build first: node scripts/build.mjs)
import { startServer } from '../tests/e2e/helpers/server.js';
import { launchBrowser, openPage } from '../tests/e2e/helpers/browser.js';

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i >= 0 ? process.argv[i + 1] : fallback;
};
const PHASE_S = Number(arg('seconds', 5));

async function measure(page, cdp, seconds) {
  const task = async () => (await cdp.send('Performance.getMetrics')).metrics.find((m) => m.name === 'TaskDuration').value;
  await page.evaluate(() => {
    window.benchRaf = 0;
    window.benchFrames = new Set();
    const loop = () => { window.benchRaf += 1; window.benchFrames.add(document.querySelector('.viewport').dataset.frame);
      window.benchLoop = requestAnimationFrame(loop); };
    window.benchLoop = requestAnimationFrame(loop);
  });
  const r0 = await page.evaluate(() => window.duetView.renders());
  const t0 = await task(), w0 = Date.now();
  await page.waitForTimeout(seconds * 1000);
  const t1 = await task(), w1 = Date.now();
  const out = await page.evaluate(() => {
    cancelAnimationFrame(window.benchLoop);
    return { raf: window.benchRaf, shown: window.benchFrames.size, renders: window.duetView.renders() };
  });
  const s = (w1 - w0) / 1000, drawn = out.renders - r0;
  return {
    seconds: s, drawnPerS: drawn / s, shownPerS: out.shown / s, rafPerS: out.raf / s,
    mainMsPerS: ((t1 - t0) * 1000) / s, mainMsPerDrawn: drawn ? ((t1 - t0) * 1000) / drawn : null,
  };
}

const server = await startServer();
const browser = await launchBrowser();
try {
  const { page } = await openPage(browser, `${server.url}/`, { viewport: { width: 1366, height: 768 } });
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Performance.enable');
  const solved = () => page.waitForFunction(() => document.querySelector('.app')?.dataset.solvePhase === 'done'
    && document.querySelector('[data-testid="measures"]')?.dataset.stale === 'false', null, { timeout: 300_000, polling: 100 });
  await page.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 60_000 });
  await solved();
  const frames = await page.evaluate(() => window.duetView.track().frames);
  const rows = {};
  rows.paused = await measure(page, cdp, PHASE_S);
  await page.getByRole('button', { name: 'Play', exact: true }).click();
  rows.playing = await measure(page, cdp, PHASE_S);
  // a solve while playing: a new scale re-solves (the measure covers the solve's first PHASE_S s)
  await page.getByRole('spinbutton', { name: 'Lead scale value' }).fill('1.25');
  await page.getByRole('spinbutton', { name: 'Lead scale value' }).press('Enter');
  await page.waitForFunction(() => document.querySelector('.app')?.dataset.solvePhase === 'solving', null, { timeout: 10_000 });
  await page.locator('.timeline').focus(); // the keys and the focus back on the page, not in the field
  rows.solving = await measure(page, cdp, PHASE_S);
  const solveStillRunning = await page.evaluate(() => document.querySelector('.app')?.dataset.solvePhase === 'solving');
  if (process.argv.includes('--json')) {
    console.log(JSON.stringify({ frames, rows, solveStillRunning }, null, 2));
  } else {
    console.log(`playback on the demo (${frames} solver frames at 30 fps), headless Chromium, SwiftShader, ${PHASE_S} s a phase`);
    console.log('| phase | drawn frames/s | playback frames shown/s | rAF/s | main-thread ms/s | main-thread ms/drawn frame |');
    console.log('|---|---|---|---|---|---|');
    const f = (x, d = 1) => (x === null ? '–' : x.toFixed(d));
    for (const [name, r] of Object.entries(rows)) {
      console.log(`| ${name} | ${f(r.drawnPerS)} | ${f(r.shownPerS)} | ${f(r.rafPerS)} | ${f(r.mainMsPerS, 0)} | ${f(r.mainMsPerDrawn)} |`);
    }
    const extra = rows.playing.mainMsPerS - rows.paused.mainMsPerS;
    console.log(`playing costs ${f(extra, 0)} ms of main-thread time a second more than paused`
      + ` (${f(rows.playing.drawnPerS ? extra / rows.playing.drawnPerS : null)} ms per drawn frame)`);
    if (!solveStillRunning) console.log('(the solve finished within the last phase)');
  }
} finally {
  await browser.close();
  await server.stop();
}

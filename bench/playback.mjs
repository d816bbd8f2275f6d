#!/usr/bin/env node
// Playback frame rate in headless Chromium (software WebGL), on the editor as built: the demo
// (CMU 22/23 #17, the arm wrestle: 6.9 s, 208 solver frames, the longest pair in the CMU folder),
// solved at its opening scales. Three phases of --seconds each: paused, playing, and playing
// while a solve runs (a scale change re-solves). For each: frames the viewer drew per second,
// playback frames shown per second, requestAnimationFrame callbacks per second, and the main
// thread's task time (Chrome's Performance.getMetrics TaskDuration) per second and per drawn
// frame, and per frame the page committed (data-frame set, drawn or not); playing minus paused
// per committed frame is what playback costs a frame. With --baseline DIR (another vite build
// of the editor, e.g. of an older commit: npx vite build --config web/vite.config.js --outDir
// ../build/web-baseline) both builds are measured in the same run, alternating, --rounds times,
// served by vite preview with the isolation headers; the ratios are the figures to read on a
// busy machine.
//   node bench/playback.mjs [--seconds 5] [--baseline build/web-baseline] [--rounds 2] [--json]
import path from 'node:path';
import { REPO_ROOT, BUILD_DIR } from '../tests/e2e/helpers/server.js';
import { preview } from './preview-server.js';
import { launchBrowser, openPage } from '../tests/e2e/helpers/browser.js';
import { waitSolved } from '../tests/e2e/helpers/editor.js';
import { tableHeader, tableRow } from './markdown.js';

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i >= 0 ? process.argv[i + 1] : fallback;
};
const PHASE_S = Number(arg('seconds', 5));
const BASELINE = arg('baseline', null);
const ROUNDS = Number(arg('rounds', BASELINE ? 2 : 1));

async function measure(page, cdp, seconds) {
  const task = async () =>
    (await cdp.send('Performance.getMetrics')).metrics.find((m) => m.name === 'TaskDuration').value;
  await page.evaluate(() => {
    window.benchRaf = 0;
    window.benchFrames = new Set();
    const loop = () => {
      window.benchRaf += 1;
      window.benchFrames.add(document.querySelector('.viewport').dataset.frame);
      window.benchLoop = requestAnimationFrame(loop);
    };
    window.benchLoop = requestAnimationFrame(loop);
    // every frame the page commits (React sets data-frame), drawn or not: the per-frame work is
    // counted against these, so the figure does not hang on how fast software WebGL draws
    window.benchCommits = 0;
    window.benchObserver = new MutationObserver((list) => {
      window.benchCommits += list.length;
    });
    window.benchObserver.observe(document.querySelector('.viewport'), { attributeFilter: ['data-frame'] });
  });
  const r0 = await page.evaluate(() => window.duetView.renders());
  const t0 = await task(),
    w0 = Date.now();
  await page.waitForTimeout(seconds * 1000);
  const t1 = await task(),
    w1 = Date.now();
  const out = await page.evaluate(() => {
    cancelAnimationFrame(window.benchLoop);
    window.benchObserver.disconnect();
    const commits = window.benchCommits;
    return { raf: window.benchRaf, shown: window.benchFrames.size, renders: window.duetView.renders(), commits };
  });
  const s = (w1 - w0) / 1000,
    drawn = out.renders - r0;
  return {
    seconds: s,
    drawnPerS: drawn / s,
    shownPerS: out.shown / s,
    rafPerS: out.raf / s,
    mainMsPerS: ((t1 - t0) * 1000) / s,
    mainMsPerDrawn: drawn ? ((t1 - t0) * 1000) / drawn : null,
    committedPerS: out.commits / s,
  };
}

/** The three phases on one build: { paused, playing, solving } figures. */
async function phases(browser, url) {
  const { page, context } = await openPage(browser, `${url}/`, { viewport: { width: 1366, height: 768 } });
  try {
    const cdp = await context.newCDPSession(page);
    await cdp.send('Performance.enable');
    const solved = () => waitSolved(page, 300_000, 100);
    await page.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 120_000 });
    await solved();
    // what follows a finished run (the keyframe curve, the naive marks) settles: up to 30 s, until
    // the main thread is busy under 50 ms in a second (on a loaded machine 3 s were not enough)
    const taskNow = async () =>
      (await cdp.send('Performance.getMetrics')).metrics.find((m) => m.name === 'TaskDuration').value;
    for (let i = 0, last = await taskNow(); i < 30; i++) {
      await page.waitForTimeout(1000);
      const now = await taskNow();
      if (now - last < 0.05) break;
      last = now;
    }
    const rows = { frames: await page.evaluate(() => window.duetView.track().frames) };
    rows.paused = await measure(page, cdp, PHASE_S);
    await page.getByRole('button', { name: 'Play', exact: true }).click();
    rows.playing = await measure(page, cdp, PHASE_S);
    // a solve while playing: a new scale re-solves (the phase covers the solve's first seconds)
    const solves = await page.evaluate(() => Number(document.querySelector('.app').dataset.solves));
    await page.getByRole('slider', { name: 'Lead scale', exact: true }).fill('1.25');
    await page.waitForFunction((n) => Number(document.querySelector('.app').dataset.solves) > n, solves, {
      timeout: 30_000,
    });
    rows.solving = await measure(page, cdp, PHASE_S);
    rows.solveOutlasted = await page.evaluate(() => document.querySelector('.app')?.dataset.solvePhase === 'solving');
    return rows;
  } finally {
    await context.close();
  }
}

const builds = [...(BASELINE ? [['baseline', BASELINE]] : []), ['current', path.relative(REPO_ROOT, BUILD_DIR)]];
const servers = [];
const runs = builds.map(() => []);
let browser = null;
try {
  for (const [, dir] of builds) servers.push(await preview(dir)); // one at a time: each takes a free port
  browser = await launchBrowser();
  for (let r = 0; r < ROUNDS; r++) {
    for (let b = 0; b < builds.length; b++) runs[b].push(await phases(browser, servers[b].url));
  }
} catch (e) {
  console.error(`bench/playback: ${e.stack ?? e}`);
  process.exitCode = 1;
} finally {
  await browser?.close();
  await Promise.all(servers.map((s) => s.stop()));
}

if (process.exitCode) process.exit();
// per build, the mean over rounds of each figure
const mean = (list, phase, key) => {
  const xs = list.map((r) => r[phase][key]).filter((x) => x !== null);
  return xs.length ? xs.reduce((a, x) => a + x, 0) / xs.length : null;
};
const figures = builds.map(([name, dir], b) => ({
  name,
  dir,
  rounds: runs[b],
  mean: Object.fromEntries(
    ['paused', 'playing', 'solving'].map((phase) => [
      phase,
      Object.fromEntries(
        ['drawnPerS', 'shownPerS', 'rafPerS', 'mainMsPerS', 'mainMsPerDrawn', 'committedPerS'].map((k) => [
          k,
          mean(runs[b], phase, k),
        ]),
      ),
    ]),
  ),
}));
if (process.argv.includes('--json')) {
  console.log(JSON.stringify(figures, null, 2));
} else {
  const f = (x, d = 1) => (x === null || x === undefined ? '–' : x.toFixed(d));
  console.log(
    `playback on the demo (${runs[0][0].frames} solver frames at 30 fps), headless Chromium, SwiftShader,` +
      ` ${PHASE_S} s a phase, ${ROUNDS} round(s), mean over rounds`,
  );
  const columns = [
    'drawn frames/s',
    'playback frames shown/s',
    'rAF/s',
    'main-thread ms/s',
    'main-thread ms/drawn frame',
  ];
  console.log(tableHeader(['build', 'phase', ...columns]));
  for (const { name, mean: m } of figures) {
    for (const phase of ['paused', 'playing', 'solving']) {
      const r = m[phase];
      const rates = [f(r.drawnPerS), f(r.shownPerS), f(r.rafPerS), f(r.mainMsPerS, 0), f(r.mainMsPerDrawn)];
      console.log(tableRow([name, phase, ...rates]));
    }
  }
  // the figure to read on a busy machine: main-thread time per played frame (each frame the
  // page commits, drawn or not), over what the paused page spends in the same time
  const perPlayed = (m, phase) =>
    m[phase].committedPerS > 0 ? (m[phase].mainMsPerS - m.paused.mainMsPerS) / m[phase].committedPerS : null;
  for (const { name, mean: m } of figures)
    console.log(
      `${name}: main-thread ms per played frame over paused: playing ${f(perPlayed(m, 'playing'))}` +
        ` (${f(m.playing.committedPerS)} frames/s committed), during a solve ${f(perPlayed(m, 'solving'))}` +
        ` (${f(m.solving.committedPerS)} frames/s committed); paused ${f(m.paused.mainMsPerS, 0)} ms/s`,
    );
  for (const { name, mean: m } of figures) {
    const extra = m.playing.mainMsPerS - m.paused.mainMsPerS;
    console.log(
      `${name}: playing costs ${f(extra, 0)} ms/s of main-thread time more than paused,` +
        ` ${f(m.playing.mainMsPerDrawn)} ms per drawn frame while playing`,
    );
  }
  if (figures.length === 2) {
    const [a, c] = figures.map((x) => x.mean);
    const ratio = (x, y) => (x && y ? (y / x).toFixed(2) : '–');
    console.log(
      `current / baseline: drawn frames/s playing x${ratio(a.playing.drawnPerS, c.playing.drawnPerS)},` +
        ` during a solve x${ratio(a.solving.drawnPerS, c.solving.drawnPerS)};` +
        ` main-thread ms per drawn frame playing x${ratio(a.playing.mainMsPerDrawn, c.playing.mainMsPerDrawn)}`,
    );
  }
}

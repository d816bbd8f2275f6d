// Opening a long take in the editor as a user does (issue 14): the real server and the built
// page (build/web), both files through "Open clips"; the page's main thread is watched with a
// PerformanceObserver for long tasks (over 50 ms: Chromium's 'longtask' entries) from the
// moment the files are given until two seconds after the take is on the timeline (the solve
// has started by then: its streamed results are on the main thread too).
// Returns { openMs, longestTaskMs, longTasksMs (their sum), count }.
import path from 'node:path';
import { startServer } from '../tests/e2e/helpers/server.js';
import { launchBrowser, openPage } from '../tests/e2e/helpers/browser.js';

function watchLongTasks() {
  window.duetLongTasks = [];
  new PerformanceObserver((list) => {
    for (const e of list.getEntries()) window.duetLongTasks.push({ at: e.startTime, ms: e.duration });
  }).observe({ type: 'longtask', buffered: false });
}

export async function editorOpenTiming(files, frames) {
  const server = await startServer();
  const browser = await launchBrowser();
  try {
    const { page } = await openPage(browser, `${server.url}/`);
    await page.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 120_000 });
    await page.evaluate(watchLongTasks);
    const p0 = await page.evaluate(() => performance.now());
    const t0 = Date.now();
    await page.getByLabel('Open clips').setInputFiles(files);
    await page.locator('.scene-title', { hasText: path.basename(files[1]) }).waitFor({ timeout: 600_000 });
    await page.waitForFunction(
      (last) => Number(document.querySelector('[aria-label="Timeline"]')?.getAttribute('max')) === last,
      frames - 1,
      { timeout: 600_000, polling: 100 },
    );
    const openMs = Date.now() - t0;
    // two seconds more: what the opening set off on the main thread (naive view, figures) is in
    await page.waitForTimeout(2000);
    const tasks = await page.evaluate((t) => window.duetLongTasks.filter((x) => x.at >= t), p0);
    return {
      openMs,
      longestTaskMs: Math.max(0, ...tasks.map((x) => x.ms)),
      longTasksMs: tasks.reduce((n, x) => n + x.ms, 0),
      count: tasks.length,
    };
  } finally {
    await browser.close();
    await server.stop();
  }
}

// Times on-the-fly retargeting in headless Chromium: serves web/src, core and public/wasm with the
// isolation headers, loads a solver input, solves once (warm-up), changes the scale and times
// Lv0, the first window and the whole run as the page sees them.
import { withSolverPage } from './solver-page.js';

const PAGE_JS = `
import { createSolverClient } from '/src/solver/solver-client.js';
import { settingsText } from '/core/solver/solver-input.js';
window.time = async (settings, frames, fps) => {
  const client = createSolverClient();
  const info = await client.ready;
  const bytes = new Uint8Array(await (await fetch('/scene.bin')).arrayBuffer());
  await client.request('setScene', { scene: bytes }, [bytes.buffer]);
  const run = (scale, job) => new Promise((resolve) => {
    const t = { windows: [] };
    const t0 = performance.now();
    const off = client.onSolveEvent((m) => {
      if (m.job !== job) return;
      const ms = performance.now() - t0;
      if (m.event === 'started') t.list = Array.from(m.windows);
      if (m.event === 'lv0') t.lv0Ms = ms;
      if (m.event === 'window') {
        t.windows.push({ first: m.first, ms });
        if (t.firstWindowMs === undefined) t.firstWindowMs = ms;
      }
      if (m.event === 'done') { t.doneMs = ms; t.report = m.report; off(); resolve(t); }
      if (m.event === 'error') { off(); resolve({ error: m.message }); }
    });
    const text = settingsText({ ...settings, scale, threads: info.poolSize });
    client.request('solve', { job, settings: text, playhead: 0 });
  });
  await run([1.05, 0.95], 1);
  const t = await run([1.1, 0.9], 2);
  // ahead of playback: playback starts when Lv0 is done; frame f is shown at lv0Ms + f / fps s
  t.aheadOfPlayback = t.windows.every((w) => w.ms <= t.lv0Ms + (w.first / fps) * 1000);
  t.threads = info.poolSize;
  t.lv1Ms = t.report.timing.lv1Ms;
  client.dispose();
  return t;
};
window.pageReady = true;
`;

export async function browserTiming(input, settings) {
  return withSolverPage(input, PAGE_JS, async (page) => {
    const t = await page.evaluate(([s, f, fps]) => window.time(s, f, fps), [settings, input.frames, input.fps]);
    if (t.error) throw new Error(t.error);
    return t;
  });
}

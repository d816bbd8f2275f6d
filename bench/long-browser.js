// Times a long take in headless Chromium as the editor's solver worker sees it: the solver input
// is sent to the worker (setScene: preprocessing), solved once (cold), then the scale changes
// with the playhead in the middle of the take; the page records when the playhead's frame
// first shows a draft (its Lv0 chunk before the bone stages), the final preview and a solved
// window, and when the whole take is done. Chromium's
// memory (the proportional set size of every process of the browser) is sampled while it runs.
import fs from 'node:fs';
import { execFileSync } from 'node:child_process';
import { withSolverPage } from './solver-page.js';

const PAGE_JS = `
import { createSolverClient } from '/src/solver/solver-client.js';
import { settingsText } from '/core/solver/solver-input.js';
window.time = async (settings, playhead, rescales) => {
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
      const edge = m.event === 'window' ? 1 : 0;
      const covers = m.first - edge <= playhead && playhead <= m.last + edge;
      // a draft: the playhead's Lv0 chunk before its bone stages (the final preview follows)
      if (m.event === 'preview' && m.draft && covers && t.draftMs === undefined) t.draftMs = ms;
      const preview = (m.event === 'preview' && !m.draft) || (m.event === 'lv0' && m.positions);
      if (preview && t.previewMs === undefined && (covers || m.event === 'lv0')) t.previewMs = ms;
      if (m.event === 'window' && covers && t.windowMs === undefined) t.windowMs = ms;
      if (m.event === 'window' && t.firstWindowMs === undefined) t.firstWindowMs = ms;
      if (m.event === 'done') { t.doneMs = ms; t.report = m.report; off(); resolve(t); }
      if (m.event === 'error') { off(); resolve({ error: m.message }); }
    });
    client.request('solve', { job, settings: settingsText({ ...settings, scale, threads: info.poolSize }), playhead });
  });
  const cold = await run([1.05, 0.95], 1);
  const warms = [];
  for (let i = 0; i < rescales; i++) warms.push(await run(i % 2 ? [1.05, 0.95] : [1.1, 0.9], 2 + i));
  client.dispose();
  return { setSceneMs, preprocessMs: scene.preprocessMs, frames: scene.frames, cold, warms, threads: info.poolSize };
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

/**
 * longBrowserTiming(input, settings, playhead, rescales = 1): the first solve (cold), then `rescales`
 * scale changes (1.1/0.9 and 1.05/0.95 in turn); `warm` is the one whose whole take took the median
 * time (a short take's re-solve is over in tens of ms, so one run of it is at the host's mercy),
 * `warmDoneMs` all of them.
 */
export async function longBrowserTiming(input, settings, playhead, rescales = 1) {
  let peakMiB = 0;
  const sampler = setInterval(() => {
    try {
      peakMiB = Math.max(peakMiB, treeRssMiB());
    } catch {
      /* ps failed */
    }
  }, 100);
  try {
    return await withSolverPage(input, PAGE_JS, async (page) => {
      const idleMiB = treeRssMiB();
      const t = await page.evaluate(([s, p, n]) => window.time(s, p, n), [settings, playhead, rescales]);
      const failed = [t.cold, ...t.warms].find((r) => r.error);
      if (failed) throw new Error(failed.error);
      peakMiB = Math.max(peakMiB, treeRssMiB());
      const byTime = [...t.warms].sort((a, b) => a.doneMs - b.doneMs);
      const { warms, ...rest } = t;
      const warm = byTime[(byTime.length - 1) >> 1];
      return { ...rest, warm, warmDoneMs: warms.map((w) => w.doneMs), peakMiB, idleMiB };
    });
  } finally {
    clearInterval(sampler);
  }
}

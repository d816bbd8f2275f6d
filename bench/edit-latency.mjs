// node bench/edit-latency.mjs: the latency of a posture edit as the editor's solver worker sees
// it, in headless Chromium, on the 10 s take of scripts/make-long-take.mjs. A scripted drag moves
// one hand's target 50 times, one move every 16 ms (a 60 Hz pointer), each move a new solve with
// the edit at the playhead; the page records, per move, the time from posting it to the first
// solved window under the playhead of that move's solve, and whether it was dropped (cancelled
// by a later move) instead. Then 50 single drags each after the previous run ended (a user's
// pace), and 50 each 30 ms after the previous one's window (that run still going: the new solve
// waits for it to stop): release-to-window, with the steps (the engine start, the worker to the
// Lv0 preview and to the window, the messages). The editor and its drawn frame:
// bench/edit-latency-editor.mjs. --baseline=DIR: another build's WASM files, run alternately
// (--rounds=N, 2 by default then). Writes build/bench/edit-latency.md.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { repoRoot } from '../tests/data-dir.js';
import { loadScene } from '../bin/commands/retarget.js';
import { buildSolverInput } from '../core/solver/solver-input.js';
import { withSolverPage } from './solver-page.js';
import { tableHeader, tableRow } from './markdown.js';

const PAGE_JS = `
import { createSolverClient } from '/src/solver/solver-client.js';
import { settingsText } from '/core/solver/solver-input.js';
window.drag = async ({ vertex, playhead, start, moves, singles }) => {
  const client = createSolverClient();
  const info = await client.ready;
  const bytes = new Uint8Array(await (await fetch('/scene.bin')).arrayBuffer());
  await client.request('setScene', { scene: bytes }, [bytes.buffer]);
  const base = { method: 'mr', lv0: 10, lv1: 5, scale: [1.1, 0.9], threads: info.poolSize };
  const jobs = new Map();
  let next = 1;
  const covers = (m) => m.first - 1 <= playhead && playhead <= m.last + 1;
  client.onSolveEvent((m) => {
    const j = jobs.get(m.job);
    if (!j) return;
    const now = performance.now() - j.t0;
    if (m.event === 'started') { j.startedAt = now; j.startMs = m.startMs; }
    if (m.event === 'preview' && covers(m) && j.previewMs === undefined) j.previewMs = m.ms;
    const hit = m.event === 'window' && covers(m);
    if (hit && j.windowMs === undefined) { j.windowMs = now; j.workerMs = m.ms; j.show(); }
    if (m.event === 'done') j.timing = m.report?.timing;
    // dropped: cancelled by a later move before it showed anything (after its window, a later
    // move cancelling the rest of its run is the normal course)
    if (m.event === 'cancelled') { if (j.windowMs === undefined) j.dropped = true; j.show(); j.resolve(); }
    if (m.event === 'done' || m.event === 'error') { j.show(); j.resolve(); }
  });
  const solve = (dx) => {
    const job = next++;
    const target = [start[0] + dx, start[1], start[2]];
    const settings = { ...base, edits: [{ vertex, frame: playhead, target, fadeIn: 10, fadeOut: 10 }] };
    const j = { t0: performance.now() };
    j.done = new Promise((r) => { j.resolve = r; });
    j.shown = new Promise((r) => { j.show = r; });
    jobs.set(job, j);
    client.request('solve', { job, settings: settingsText(settings), playhead });
    return j;
  };
  await solve(0).done; // warm-up: the factorisations of this edit's windows
  const dragged = [];
  for (let i = 1; i <= moves; i++) {
    dragged.push(solve(0.1 * i / moves));
    await new Promise((r) => setTimeout(r, 16));
  }
  await Promise.all(dragged.map((j) => j.done));
  // single drags: each after the previous run has ended (a user's pace: the whole 10 s take is
  // solved well within a second), or 30 ms after the previous one's window (its run still going:
  // the new solve waits for it to stop)
  const singleDrags = async (untilDone) => {
    const out = [];
    for (let i = 0; i < singles; i++) {
      const j = solve(0.1 * ((i % 10) + 1) / 10);
      await (untilDone ? j.done : j.shown);
      const { windowMs, startedAt, startMs, previewMs, workerMs, timing } = j;
      out.push({ windowMs, startedAt, startMs, previewMs, workerMs, timing });
      await new Promise((r) => setTimeout(r, 30));
    }
    await Promise.all([...jobs.values()].map((x) => x.done));
    return out;
  };
  const released = await singleDrags(true);
  const overlapping = await singleDrags(false);
  client.dispose();
  const perMove = dragged.map((j) => ({ ms: j.windowMs ?? null, dropped: Boolean(j.dropped) }));
  return { threads: info.poolSize, dragged: perMove, released, overlapping };
};
window.pageReady = true;
`;

const q = (xs, p) => {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor(p * s.length))];
};
const files = ['22', '23'].map((s) => path.join(repoRoot, 'build/long', `long-10s-${s}.bvh`));
if (!files.every((f) => fs.existsSync(f)))
  execFileSync(process.execPath, [path.join(repoRoot, 'scripts/make-long-take.mjs'), '--seconds', '10'], {
    stdio: 'inherit',
  });
const scene = await loadScene(files);
const input = buildSolverInput(scene, { fps: 30 });
const playhead = Math.floor(input.frames / 2);
// the right hand of the first performer
const hand = scene.characters[0].joints.findIndex((j) => j.name === 'RightHand');
const vertex = input.vertexInfo.jointToVertex[0][hand];
const start = Array.from(
  input.positions.subarray((playhead * input.vertices + vertex) * 3, (playhead * input.vertices + vertex) * 3 + 3),
);
// --baseline=DIR: another build's WASM files (DIR/duet.js ...), run alternately with this one's
const baseline = process.argv.find((a) => a.startsWith('--baseline='))?.slice(11);
const rounds = Number(process.argv.find((a) => a.startsWith('--rounds='))?.slice(9) ?? (baseline ? 2 : 1));
const variants = baseline
  ? [
      ['before', path.resolve(baseline)],
      ['after', process.env.DUET_WASM_DIR],
    ]
  : [['', null]];
const results = new Map(variants.map(([name]) => [name, []]));
for (let round = 0; round < rounds; round++)
  for (const [name, dir] of variants) {
    if (dir) process.env.DUET_WASM_DIR = dir;
    else delete process.env.DUET_WASM_DIR;
    const run = (page) => {
      page.on('console', (m) => process.env.DEBUG_PAGE && console.log('page:', m.text()));
      page.on('crash', () => console.log('the page crashed'));
      page.on('pageerror', (e) => console.log('page error:', e.message));
      return page.evaluate((a) => window.drag(a), {
        vertex,
        playhead,
        start,
        moves: Number(process.env.MOVES ?? 50),
        singles: Number(process.env.SINGLES ?? 50),
      });
    };
    results.get(name).push(await withSolverPage(input, PAGE_JS, run));
  }

const f1 = (x) => (x === undefined || x === null || Number.isNaN(x) ? '-' : x.toFixed(1));
const stats = (xs) => [xs.length, f1(q(xs, 0.5)), f1(q(xs, 0.95)), f1(Math.max(...xs))];
const median = (xs) => f1(q(xs, 0.5));
const threads = results.values().next().value[0].threads;
const lines = [
  `# Duet: edit latency (solver worker, headless Chromium)\n`,
  `${new Date().toISOString().slice(0, 16)}Z, ${os.availableParallelism()} cores, ` +
    `load average ${os.loadavg()[0].toFixed(1)}, ${threads} threads; ` +
    `10 s take (${input.frames} frames at 30 fps), vertex ${vertex}, playhead ${playhead}; MR (10,5), scale 1.1/0.9; ` +
    `${rounds} round(s)${baseline ? ', before and after alternated' : ''}.\n`,
  tableHeader(['build', 'case', 'count', 'median ms', 'p95 ms', 'max ms']),
];
const breakdown = [
  '',
  'Single drags after the previous run ended, medians (ms): from the post to the `started` event (the message ' +
    'in, the engine start), the engine start alone (settings, targets, keyframes), the worker from the run start to ' +
    'the Lv0 preview under the playhead and to its window, the rest (messages both ways, the 2 ms poll), and the ' +
    "finished run's whole Lv0 and total.\n",
  tableHeader([
    'build',
    'to started',
    'engine start',
    'worker: preview',
    'worker: window',
    'messages',
    'Lv0 all',
    'run',
  ]),
];
for (const [name, runs] of results) {
  const dragged = runs.flatMap((r) => r.dragged);
  const shown = dragged.filter((d) => d.ms !== null).map((d) => d.ms);
  const released = runs.flatMap((r) => r.released);
  const overlapping = runs.flatMap((r) => r.overlapping);
  const dropped = dragged.filter((d) => d.dropped).length;
  lines.push(
    tableRow([
      name,
      `drag: ${runs.length} x 50 moves 16 ms apart: ${shown.length} shown, ${dropped} dropped`,
      ...stats(shown),
    ]),
    tableRow([name, "the drag's last move (the release)", ...stats(runs.map((r) => r.dragged.at(-1).ms))]),
    tableRow([
      name,
      'single drags, previous run ended: release to its window',
      ...stats(released.map((x) => x.windowMs)),
    ]),
    tableRow([
      name,
      "single drags 30 ms after the previous one's window (its run cancelled)",
      ...stats(overlapping.map((x) => x.windowMs)),
    ]),
  );
  breakdown.push(
    tableRow([
      name,
      median(released.map((x) => x.startedAt)),
      median(released.map((x) => x.startMs)),
      median(released.map((x) => x.previewMs)),
      median(released.map((x) => x.workerMs)),
      median(released.map((x) => x.windowMs - x.startMs - x.workerMs)),
      median(released.map((x) => x.timing?.lv0Ms)),
      median(released.map((x) => x.timing?.totalMs)),
    ]),
  );
}
lines.push(...breakdown);
console.log(lines.join('\n'));
fs.mkdirSync(path.join(repoRoot, 'build/bench'), { recursive: true });
fs.writeFileSync(path.join(repoRoot, 'build/bench/edit-latency.md'), lines.join('\n') + '\n');

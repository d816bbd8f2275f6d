// node bench/edit-latency.mjs: the latency of a posture edit as the editor's solver worker sees
// it, in headless Chromium, on the 10 s take of scripts/make-long-take.mjs. A scripted drag moves
// one hand's target 50 times, one move every 16 ms (a 60 Hz pointer), each move a new solve with
// the edit at the playhead; the page records, per move, the time from posting it to the first
// solved window under the playhead of that move's solve, and whether it was dropped (cancelled
// by a later move) instead. Then 50 single drags (move, release, wait): release-to-window.
// What it leaves out: the editor's own work and the frame rendered by three.js (the e2e
// editor is another helper's); the figures are message passing + solve + message back.
// Writes build/bench/edit-latency.md.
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
  client.onSolveEvent((m) => {
    const j = jobs.get(m.job);
    if (!j) return;
    const hit = m.event === 'window' && m.first - 1 <= playhead && playhead <= m.last + 1;
    if (hit && j.windowMs === undefined) { j.windowMs = performance.now() - j.t0; j.resolve(); }
    // dropped: cancelled by a later move before it showed anything (after its window, a later
    // move cancelling the rest of its run is the normal course)
    if (m.event === 'cancelled') { if (j.windowMs === undefined) j.dropped = true; j.resolve(); }
    if (m.event === 'done' || m.event === 'error') j.resolve();
  });
  const solve = (dx) => {
    const job = next++;
    const target = [start[0] + dx, start[1], start[2]];
    const settings = { ...base, edits: [{ vertex, frame: playhead, target, fadeIn: 10, fadeOut: 10 }] };
    const j = { t0: performance.now() };
    j.done = new Promise((r) => { j.resolve = r; });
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
  const released = [];
  for (let i = 0; i < singles; i++) {
    const j = solve(0.1 * ((i % 10) + 1) / 10);
    await j.done;
    released.push(j.windowMs);
    await new Promise((r) => setTimeout(r, 30));
  }
  client.dispose();
  const moves = dragged.map((j) => ({ ms: j.windowMs ?? null, dropped: Boolean(j.dropped) }));
  return { threads: info.poolSize, dragged: moves, released };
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
const r = await withSolverPage(input, PAGE_JS, (page) =>
  page.evaluate((a) => window.drag(a), { vertex, playhead, start, moves: 50, singles: 50 }),
);
const shown = r.dragged.filter((d) => d.ms !== null).map((d) => d.ms);
const lines = [
  `# Duet: edit latency (solver worker, headless Chromium)\n`,
  `${new Date().toISOString().slice(0, 16)}Z, ${os.availableParallelism()} cores, ` +
    `load average ${os.loadavg()[0].toFixed(1)}, ${r.threads} threads; ` +
    `10 s take (${input.frames} frames at 30 fps), vertex ${vertex}, playhead ${playhead}; MR (10,5), scale 1.1/0.9.\n`,
  tableHeader(['', 'count', 'median ms', 'p95 ms', 'max ms']),
  tableRow([
    'drag: 50 moves 16 ms apart, move to its window under the playhead',
    `${shown.length} shown, ${r.dragged.filter((d) => d.dropped).length} dropped`,
    ...[q(shown, 0.5)?.toFixed(1), q(shown, 0.95)?.toFixed(1), Math.max(...shown).toFixed(1)],
  ]),
  `| the drag's last move (the release) | 1 | ${r.dragged.at(-1).ms?.toFixed(1)} | - | - |`,
  tableRow([
    '50 single drags, release to its window',
    r.released.length,
    ...[q(r.released, 0.5).toFixed(1), q(r.released, 0.95).toFixed(1), Math.max(...r.released).toFixed(1)],
  ]),
];
console.log(lines.join('\n'));
fs.mkdirSync(path.join(repoRoot, 'build/bench'), { recursive: true });
fs.writeFileSync(path.join(repoRoot, 'build/bench/edit-latency.md'), lines.join('\n') + '\n');

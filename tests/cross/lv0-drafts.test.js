// Lv0 drafts (issue #14, the first result at the playhead): an Lv0 chunk above the bone error bar
// runs on in bone stages; before them, its keyframes go to the live buffer as a draft, which the
// worker's solve session sends as a 'preview' with draft: true. Over the real WASM module and its
// pthreads, through the session the solver worker runs (core/solver/solve-session.js): drafts come,
// each before its window's final preview and that before its solved window, and every solved
// frame is the one a run without a live buffer (so without drafts) solves. Needs `node scripts/build.mjs`.
// SPDX-License-Identifier: GPL-3.0-or-later
import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';
import { cmuTakes } from '../data-dir.js';
import { loadScene } from '../../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../../core/solver/solver-input.js';
import { disposeDuetModule, loadDuetModule } from '../../core/solver/wasm-module.js';
import { createSolveSession } from '../../core/solver/solve-session.js';
import { createWasmSolver } from '../../core/solver/wasm-engine.js';

const [A, B] = cmuTakes().find((t) => t[0].includes('22_17')) ?? cmuTakes()[0];
// small chunks (several of them on 10 s) and a low bone error bar: every chunk runs on in stages
const SETTINGS = {
  method: 'mr',
  scale: [1.2, 0.8],
  lv0: 10,
  lv1: 5,
  lv0Chunk: 8,
  lv0Overlap: 3,
  boneErrorBar: 0.001,
  lv0Max: 40, // up to six bone stages: each chunk's draft stands long enough for the 2 ms poll to see it
  threads: 2,
};

let module, bytes;
before(async () => {
  module = await loadDuetModule({ poolSize: 2 });
  bytes = encodeSolverInput(buildSolverInput(await loadScene([A, B]), { fps: 30 }));
});
after(() => {
  if (module) disposeDuetModule(module);
});

/** The session's events of one solve, in the order it posted them. */
async function sessionEvents(settings, playhead) {
  const events = [];
  let done = null;
  const ended = new Promise((resolve) => (done = resolve));
  const session = createSolveSession((msg) => {
    events.push(msg);
    if (['done', 'error', 'cancelled'].includes(msg.event)) done();
  });
  await session.setScene(module, { scene: bytes.slice() });
  session.solve(module, { job: 1, settings, playhead });
  await ended;
  return events; // the session's solver goes with the module (after)
}

test('a chunk in bone stages is drafted first; the solved frames are those of a run without drafts', async () => {
  const text = settingsText(SETTINGS);
  const events = await sessionEvents(text, 150);
  const last = events.at(-1);
  assert.equal(last.event, 'done', last.message);
  const started = events.find((e) => e.event === 'started');
  const windows = [];
  for (let i = 0; i < started.windows.length; i += 2) windows.push([started.windows[i], started.windows[i + 1]]);
  assert.ok(last.report.timing.lv0Chunks >= 3, `chunks: ${last.report.timing.lv0Chunks}`);

  const previews = events.map((e, at) => ({ ...e, at })).filter((e) => e.event === 'preview');
  const drafts = previews.filter((e) => e.draft);
  assert.ok(drafts.length > 0, 'no draft preview came');
  let differs = 0;
  windows.forEach(([k0, k1], w) => {
    const covering = previews.filter((e) => e.first <= k0 && k1 <= e.last);
    const draft = covering.filter((e) => e.draft),
      final = covering.filter((e) => !e.draft);
    const solved = events.findIndex((e) => e.event === 'window' && e.index === w);
    assert.ok(draft.length <= 1 && final.length === 1, `window ${w}: ${draft.length} drafts, ${final.length} finals`);
    assert.ok(solved > final[0].at, `window ${w}: solved before its final preview`);
    if (!draft.length) return;
    assert.ok(draft[0].at < final[0].at, `window ${w}: its draft after its final preview`);
    // the draft is the chunk before its stages, not a copy of the final preview
    const V3 = draft[0].positions.length / (draft[0].last - draft[0].first + 1);
    const frame = (e, f) => e.positions.subarray((f - e.first) * V3, (f - e.first + 1) * V3);
    for (let f = k0; f <= k1; f++) {
      const a = frame(draft[0], f),
        b = frame(final[0], f);
      assert.ok(a.every(Number.isFinite), `window ${w}: a draft frame not finite`);
      differs += a.some((x, i) => x !== b[i]) ? 1 : 0;
    }
  });
  assert.ok(differs > 0, 'every draft frame equals its final preview');

  // the same settings on a synchronous run (no live buffer, no drafts): the same solved frames
  const solver = createWasmSolver(module, bytes, { threads: 2 });
  let reference;
  try {
    reference = solver.run(text).positions;
  } finally {
    solver.dispose();
  }
  for (const e of events.filter((m) => m.event === 'window')) {
    const size = e.positions.length / (e.last - e.first + 1);
    const expected = Float32Array.from(reference.subarray(e.first * size, (e.last + 1) * size));
    assert.deepEqual(e.positions, expected, `window ${e.index} (frames ${e.first}..${e.last})`);
  }
  for (const e of previews.filter((m) => !m.draft)) {
    const size = e.positions.length / (e.last - e.first + 1);
    for (const k of started.keyframes.filter((f) => f >= e.first && f <= e.last)) {
      const expected = Float32Array.from(reference.subarray(k * size, (k + 1) * size));
      assert.deepEqual(e.positions.subarray((k - e.first) * size, (k - e.first + 1) * size), expected, `key ${k}`);
    }
  }
});

// One cancellation layer (issue #12): the editor's retarget controller (web/src/app), the page's
// retarget session and the worker's solve session (core/solver) over the real WASM module and its
// pthread pool, in one Node process: the worker's requests are called as solver.worker.js calls
// them, its events delivered as the page receives them. Each solve has one token (an AbortSignal)
// from the controller down to the engine. A cancelled solve's results never reach the controller's
// state or the session's listeners, its run stops (the worker reports it cancelled, the engine
// joined, windows left unsolved) and the next solve completes. A run whose event the page cannot take
// ends with an error, and the next solve completes. The controller hands a run's pieces on at once when
// they change the frame under the playhead, the others at most every LIVE_EMIT_MS, the end at once.
// Needs `node scripts/build.mjs`.
// SPDX-License-Identifier: GPL-3.0-or-later
import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';
import { cmuTakes } from '../data-dir.js';
import { loadScene } from '../../bin/commands/retarget.js';
import { disposeDuetModule, loadDuetModule } from '../../core/solver/wasm-module.js';
import { createSolveSession } from '../../core/solver/solve-session.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../../core/solver/solver-input.js';
import { createRetargetSession, FRAME_SOLVED } from '../../core/solver/retarget-session.js';
import { createRetargetController, LIVE_EMIT_MS } from '../../web/src/app/retarget-controller.js';

const [A, B] = cmuTakes().find((t) => t[0].includes('22_17')) ?? cmuTakes()[0];
const LONG = { method: 'mr', scale: [1.2, 0.8], lv0: 10, lv1: 40 }; // many windows, slow ones
const SHORT = { method: 'mr', scale: [1.1, 0.9], lv0: 5, lv1: 3 };

let module, scene;
const events = []; // every event the worker posted, in order, with the time it was posted (per test)
let refuse = null; // (msg) => true: the page cannot take that event (posting it throws), once

/** A solver client in this process: solver.worker.js's dispatch without the worker boundary. */
function localClient() {
  const listeners = new Set();
  const worker = createSolveSession((msg) => {
    if (refuse?.(msg)) {
      refuse = null;
      throw new Error('the page could not take the event');
    }
    events.push({ ...msg, at: performance.now() });
    queueMicrotask(() => {
      for (const cb of listeners) cb(msg);
    });
  });
  return {
    async request(type, fields = {}) {
      await null; // like a message: never inside the caller's call
      return { ...(await worker[type](module, { ...fields, type })).reply, type };
    },
    onSolveEvent(cb) {
      listeners.add(cb);
      return () => listeners.delete(cb);
    },
  };
}

const until = async (what, timeoutMs = 120_000) => {
  const t0 = performance.now();
  while (!what()) {
    if (performance.now() - t0 > timeoutMs) throw new Error('timed out');
    await new Promise((r) => setTimeout(r, 5));
  }
};
const of = (job, event) => events.filter((e) => e.job === job && (!event || e.event === event));

before(async () => {
  module = await loadDuetModule({ poolSize: 2 });
  scene = await loadScene([A, B]);
});
after(() => {
  if (module) disposeDuetModule(module);
});

test('the editor: a new setting aborts the solve in flight; none of its results reach the state', async () => {
  events.length = 0;
  const states = [];
  const rc = createRetargetController(localClient(), { threads: 2, onState: (s) => states.push(s) });
  try {
    await rc.setScene(scene);
    rc.solve(LONG, 0);
    const first = rc.state.live.job;
    await until(() => of(first, 'window').length >= 1);
    const windows = of(first, 'started')[0].windows.length / 2;
    const seen = states.length;
    rc.solve(SHORT, 0);
    const second = rc.state.live.job;
    assert.notEqual(second, first);
    await until(() => rc.state.phase === 'done');
    // the worker stopped the first run: cancelled, with windows never solved, the engine joined
    const end = of(first).at(-1);
    assert.equal(end.event, 'cancelled', `the first run ended ${end.event}`);
    assert.equal(end.report.cancelled, true, "the engine's report says cancelled");
    const solved = of(first, 'window').length;
    assert.ok(solved < windows, `the first run stopped with ${solved} of ${windows} windows solved`);
    // what reached the controller's state after the abort belongs to the second solve alone
    const later = states.slice(seen).filter((s) => s.live);
    assert.ok(later.length > 0);
    assert.ok(
      later.every((s) => s.live.job === second),
      'no state after the abort carries the first solve',
    );
    assert.equal(rc.state.live.job, second);
    assert.ok(rc.state.live.report.metrics.boneErrorPct < 1, 'the second solve completes');
  } finally {
    rc.dispose();
  }
});

test("the editor: a run's pieces reach the state at once at the playhead, the others every LIVE_EMIT_MS", async () => {
  events.length = 0;
  const calls = []; // [time, phase, the playhead frame's state] per onState of the run
  const PLAYHEAD = 150;
  let job = null;
  const rc = createRetargetController(localClient(), {
    threads: 2,
    onState: (s) => {
      if (job !== null && s.live?.job === job) calls.push([performance.now(), s.phase, s.live.frameState[PLAYHEAD]]);
    },
  });
  try {
    await rc.setScene(scene);
    rc.solve(LONG, PLAYHEAD);
    job = rc.state.live.job;
    await until(() => rc.state.phase === 'done');
    const pieces = of(job).filter((e) => ['preview', 'lv0', 'solving', 'window'].includes(e.event));
    const solving = calls.filter(([, phase]) => phase === 'solving');
    assert.ok(pieces.length > 40, `a run of ${pieces.length} pieces`);
    assert.ok(solving.length < pieces.length / 2, `${solving.length} states for ${pieces.length} pieces`);
    // the window under the playhead: in the state in the same turn as its event
    const mine = of(job, 'window').find((e) => e.first <= PLAYHEAD && PLAYHEAD <= e.last);
    const shown = calls.find(([, , state]) => state === FRAME_SOLVED);
    assert.ok(shown[0] - mine.at < LIVE_EMIT_MS / 2, `shown ${(shown[0] - mine.at).toFixed(1)} ms after its event`);
    // the others: one state per interval, or one for a change at the playhead
    for (let i = 1; i < solving.length; i++) {
      const [t, , state] = solving[i];
      const [t0, , state0] = solving[i - 1];
      if (state === state0) assert.ok(t - t0 >= LIVE_EMIT_MS - 2, `states ${(t - t0).toFixed(1)} ms apart`);
    }
    // the end at once, with the run's last positions
    const [end, endPhase] = calls.at(-1);
    assert.equal(endPhase, 'done');
    assert.ok(end - of(job, 'done')[0].at < LIVE_EMIT_MS / 2, 'the report reaches the state at once');
    assert.equal(rc.state.live, rc.session.live);
  } finally {
    rc.dispose();
  }
});

test("the session: an aborted signal drops the job's events, resolves it null and stops the run", async () => {
  events.length = 0;
  const session = createRetargetSession(localClient());
  await session.setScene(scene, { fps: 30 });
  let changes = 0;
  session.onChange(() => changes++);
  const token = new AbortController();
  const job = session.solve(LONG, { playhead: 0, signal: token.signal });
  await until(() => of(job.job, 'window').length >= 1);
  const live = session.live;
  const frozen = Float32Array.from(live.positions);
  const states = Uint8Array.from(live.frameState);
  token.abort();
  const abortedAt = performance.now();
  assert.equal(await job.done, null, 'done resolves null at once');
  const seen = changes;
  await until(() => of(job.job).at(-1).event === 'cancelled');
  const after = of(job.job).filter((e) => e.at > abortedAt && e.event !== 'cancelled');
  // events the worker had in hand when the abort came are posted, and dropped on this side
  assert.equal(changes, seen, `no listener heard of the ${after.length} events posted after the abort`);
  assert.deepEqual(live.positions, frozen, 'live positions untouched after the abort');
  assert.deepEqual(live.frameState, states, 'frame states untouched after the abort');
  // the token is used once: a later solve on the same session runs to the end
  const next = session.solve(SHORT, { playhead: 0 });
  assert.ok((await next.done).metrics.boneErrorPct < 1);
});

test('the session: a signal aborted before the solve starts: the worker never hears of it', async () => {
  events.length = 0;
  const requests = [];
  const client = localClient();
  const request = client.request;
  client.request = (type, fields) => (requests.push(type), request(type, fields));
  const session = createRetargetSession(client);
  await session.setScene(scene, { fps: 30 });
  const token = new AbortController();
  token.abort();
  let changes = 0;
  session.onChange(() => changes++);
  const job = session.solve(LONG, { playhead: 0, signal: token.signal });
  assert.equal(await job.done, null, 'done resolves null');
  await new Promise((r) => setTimeout(r, 50));
  assert.deepEqual(of(job.job), [], 'the worker posted nothing for it');
  assert.deepEqual(requests, ['setScene'], 'no solve (nor cancel) request left the page');
  assert.equal(changes, 0, 'no listener heard of it');
  // the session is not stuck on the dropped solve: the next one runs to the end
  const next = session.solve(SHORT, { playhead: 0 });
  assert.ok((await next.done).metrics.boneErrorPct < 1);
});

test('the worker: a solve aborted while it waits never starts; dispose aborts the run in flight', async () => {
  events.length = 0;
  const states = [];
  const rc = createRetargetController(localClient(), { threads: 2, onState: (s) => states.push(s) });
  await rc.setScene(scene);
  rc.solve(LONG, 0);
  const first = rc.state.live.job;
  await until(() => of(first, 'started').length === 1);
  rc.solve(LONG, 0); // waits for the first run to stop ...
  const queued = rc.state.live.job;
  rc.solve(SHORT, 0); // ... and is aborted before it could start
  const last = rc.state.live.job;
  await until(() => rc.state.phase === 'done');
  assert.deepEqual(
    of(queued).map((e) => e.event),
    ['cancelled'],
    'the queued solve ended without a run',
  );
  assert.equal(of(first).at(-1).event, 'cancelled');
  assert.equal(of(last).at(-1).event, 'done');
  // dispose: the token of the run in flight follows the controller's life
  rc.solve(LONG, 0);
  const disposed = rc.state.live.job;
  await until(() => of(disposed, 'started').length === 1);
  const seen = states.length;
  rc.dispose();
  await until(() => of(disposed).at(-1).event === 'cancelled');
  assert.equal(states.length, seen, 'nothing reaches onState after dispose');
});

test("cancelled runs hand the module's pthreads back: the pool is the same size and idle after them", () => {
  const { unusedWorkers, runningWorkers } = module.PThread; // Emscripten's pool (poolSize: 2 above)
  assert.equal(runningWorkers.length, 0, 'no pthread left running by a cancelled run');
  assert.equal(unusedWorkers.length, 2, 'none lost, none added');
});

test('the session: an event the page cannot take ends its job with an error, and the next solve runs', async () => {
  events.length = 0;
  const client = localClient();
  await client.request('setScene', { scene: encodeSolverInput(buildSolverInput(scene, { fps: 30 })) });
  refuse = (msg) => msg.event === 'window';
  await client.request('solve', { job: 1, settings: settingsText({ ...SHORT, threads: 2 }), playhead: 0 });
  await until(() => of(1, 'error').length === 1);
  assert.equal(of(1, 'error')[0].message, 'the page could not take the event');
  assert.equal(of(1, 'done').length, 0);
  await client.request('solve', { job: 2, settings: settingsText({ ...SHORT, threads: 2 }), playhead: 0 });
  await until(() => of(2, 'done').length === 1);
  assert.ok(of(2, 'done')[0].report.metrics.boneErrorPct < 1, 'the next solve completes');
});

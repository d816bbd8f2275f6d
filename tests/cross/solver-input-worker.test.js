// The take worker (web/src/app/solver-input.worker.js, issue 14) in one Node process: its messages
// answered as the page receives them (a stand-in `self`, replies structured-cloned as postMessage
// does). What the editor gets from it is what it built on its own thread before: the encoded scene
// byte for byte, the input's arrays, the naive retarget and the break frames. With shared memory
// (crossOriginIsolated) the positions come on a SharedArrayBuffer.
// SPDX-License-Identifier: GPL-3.0-or-later
import assert from 'node:assert/strict';
import { before, test } from 'node:test';
import { cmuTakes } from '../data-dir.js';
import { loadScene } from '../../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput } from '../../core/solver/solver-input.js';
import { naiveRetarget, scaledRadii } from '../../core/solver/naive-retarget.js';
import { breakFrames } from '../../web/src/model/naive-breaks.js';

const [A, B] = cmuTakes()[0];
let scene;
const replies = [];
let ask;

before(async () => {
  scene = await loadScene([A, B]);
  globalThis.self = { postMessage: (msg, transfer = []) => replies.push(structuredClone(msg, { transfer })) };
  await import('../../web/src/app/solver-input.worker.js');
  let id = 0;
  ask = (type, fields) => {
    id += 1;
    self.onmessage({ data: structuredClone({ ...fields, type, id }) });
    const reply = replies.find((r) => r.id === id);
    if (reply.error) throw new Error(reply.error);
    return reply;
  };
});

test('the worker builds the input the page did: the same bytes, arrays and counts', () => {
  const here = buildSolverInput(scene, { fps: 30 });
  const { input, bytes } = ask('build', { scene, fps: 30 });
  assert.deepEqual(Buffer.from(bytes), Buffer.from(encodeSolverInput(here)), 'encoded scene byte for byte');
  assert.equal(input.frames, here.frames);
  assert.equal(input.vertices, here.vertices);
  assert.deepEqual(Array.from(input.positions), Array.from(here.positions));
  assert.deepEqual(input.bones, here.bones);
  assert.deepEqual(input.frameMap, here.frameMap);
  assert.deepEqual(input.vertexInfo.jointToVertex, here.vertexInfo.jointToVertex);
  assert.equal(input.vertexInfo.positionsAt, undefined, 'the function stays behind (the client puts one back)');
});

test('naive and break frames from the held input equal those made on the page', () => {
  const here = buildSolverInput(scene, { fps: 30 });
  const { id } = ask('build', { scene, fps: 30 });
  const scales = { scale: [1.2, 0.85], segmentScale: [{ arms: 1.1 }, {}] };
  const { positions } = ask('naive', { input: id, scales });
  const naive = naiveRetarget(here, scales);
  assert.deepEqual(Array.from(positions), Array.from(naive));
  const opts = { plants: [[here.characters[0].feet[0].ankle, 0, 20]], radii: scaledRadii(here, scales) };
  const result = Float32Array.from(here.positions);
  const breaks = ask('breaks', { input: id, scales, plants: opts.plants, positions: result });
  assert.deepEqual(breaks.naive, breakFrames(here, naive, opts));
  assert.deepEqual(breaks.result, breakFrames(here, result, opts));
  assert.ok(breaks.naive.contact.length + breaks.naive.overlap.length > 0, 'naive breaks somewhere at these scales');
});

test('the input shown while the next is built stays held; a released one is refused with a message', () => {
  const { id } = ask('build', { scene, fps: 30 });
  const next = ask('build', { scene, fps: 30 });
  assert.ok(ask('naive', { input: id, scales: { scale: [1, 1] } }).positions.length > 0, 'the first is still held');
  ask('release', { input: id });
  assert.throws(() => ask('naive', { input: id, scales: { scale: [1, 1] } }), /no longer held/);
  assert.ok(ask('naive', { input: next.id, scales: { scale: [1, 1] } }).positions.length > 0, 'the next one is');
});

test('cross-origin isolated, the positions come on shared memory (no copy on the page)', () => {
  globalThis.crossOriginIsolated = true;
  try {
    const { input, id } = ask('build', { scene, fps: 30 });
    assert.ok(input.positions.buffer instanceof SharedArrayBuffer);
    assert.deepEqual(Array.from(input.positions), Array.from(buildSolverInput(scene, { fps: 30 }).positions));
    const { positions } = ask('naive', { input: id, scales: { scale: [1.1, 0.9] } });
    assert.ok(positions.buffer instanceof SharedArrayBuffer);
  } finally {
    delete globalThis.crossOriginIsolated;
  }
});

// The page's solves leave a core to the render loop (core/solver/solve-threads.js).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { solveThreads } from '../solver/solve-threads.js';

test('a solve in the page leaves one core for the render loop', () => {
  assert.equal(solveThreads(2, 2), 1, '2 cores: one solves, one draws');
  assert.equal(solveThreads(4, 4), 3);
  assert.equal(solveThreads(4, 16), 4, 'never more than the pool');
  assert.equal(solveThreads(8, 1), 1, 'one core: still one thread');
  assert.equal(solveThreads(4, undefined), 1, 'cores unknown: one thread');
  assert.equal(solveThreads(0, 8), 1);
});

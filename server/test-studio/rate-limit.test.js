// The write rate limit is one budget per client for the whole deployment: writes through two
// processes add up (PostgreSQL counts them), reads stay free, and the window ends for both.
import { test, after, before } from 'node:test';
import assert from 'node:assert/strict';
import { upload, tinyBvh } from '../test/helpers.js';
import { startServer, namespace } from './servers.js';

const ns = namespace();
// A window far longer than six uploads take on a busy machine; the reset is awaited from Retry-After.
const LIMIT = { WRITE_RATE_LIMIT_MAX: '5', WRITE_RATE_LIMIT_WINDOW_MS: '30000' };
let a;
let b;
before(async () => {
  a = await startServer({ ...ns, ...LIMIT });
  b = await startServer({ ...ns, ...LIMIT });
});
after(async () => {
  await Promise.all([a?.stop(), b?.stop()]);
});

test('writes through two processes share one budget per client; the window resets for both', async () => {
  const statuses = [];
  for (let i = 0; i < 6; i++) {
    statuses.push((await upload(i % 2 ? b.url : a.url, [{ name: `r${i}.bvh`, bytes: tinyBvh(2 + i) }])).res.status);
  }
  assert.deepEqual(statuses, [201, 201, 201, 201, 201, 429], 'the sixth write, whichever process gets it, is refused');
  const refused = await upload(a.url, [{ name: 'again.bvh', bytes: tinyBvh(30) }]);
  assert.equal(refused.body.error, 'rate_limited');
  assert.equal((await fetch(`${b.url}/api/health`)).status, 200, 'reads are not counted');
  const wait = Number(refused.res.headers.get('retry-after'));
  assert.ok(wait > 0 && wait <= 30, `Retry-After ${wait} s`);
  await new Promise((r) => setTimeout(r, wait * 1000 + 500));
  assert.equal((await upload(b.url, [{ name: 'later.bvh', bytes: tinyBvh(31) }])).res.status, 201);
});

// The object store goes away under a running server: requests that need bytes answer 503
// storage_unavailable with a clear message (metadata still answers), and once the store is
// back the same server process serves again, with no restart of its own. This file runs its
// own SeaweedFS, since it stops it.
import { test, after, before } from 'node:test';
import assert from 'node:assert/strict';
import { upload, tinyBvh } from '../test/helpers.js';
import { startServer, namespace } from './servers.js';
import { startSeaweed } from '../../tests/services/seaweed.js';

let weed;
let server;
before(async () => {
  weed = await startSeaweed({ bucket: 'outage' });
  server = await startServer({ ...namespace(), ...weed.env });
});
after(async () => {
  await server?.stop();
  await weed?.destroy();
});

test('object store down: 503 with a clear message; back up: the same process serves again', async () => {
  const bytes = tinyBvh(12);
  const { res, body } = await upload(server.url, [{ name: 'before.bvh', bytes }]);
  assert.equal(res.status, 201, JSON.stringify(body));
  const c = body.clips[0];

  await weed.stop();
  const file = await fetch(`${server.url}/api/clips/${c.id}/file`);
  assert.equal(file.status, 503);
  const err = await file.json();
  assert.equal(err.error, 'storage_unavailable');
  assert.match(err.detail, /object store is not reachable/);
  const up = await upload(server.url, [{ name: 'during.bvh', bytes: tinyBvh(13) }]);
  assert.equal(up.res.status, 503, JSON.stringify(up.body));
  assert.equal(up.body.error, 'storage_unavailable');
  assert.equal((await fetch(`${server.url}/api/clips/${c.id}`)).status, 200, 'metadata lives in PostgreSQL');

  await weed.start();
  const again = await fetch(`${server.url}/api/clips/${c.id}/file`);
  assert.equal(again.status, 200);
  assert.ok(Buffer.from(await again.arrayBuffer()).equals(bytes));
  const later = await upload(server.url, [{ name: 'after.bvh', bytes: tinyBvh(14) }]);
  assert.equal(later.res.status, 201, JSON.stringify(later.body));
  assert.equal(server.child.exitCode, null, 'the server never restarted');
});

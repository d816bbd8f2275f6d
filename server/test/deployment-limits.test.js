// The deployment's limits (issue 14): MAX_UPLOAD_MB and MAX_FRAMES are settings with defaults that
// admit a 10-minute take; GET /api/limits states them (the editor applies them before it sends
// anything); beyond them the answer names the limit and the setting: 413 for the bytes, 400 for
// the frames (read by the real reader processes, which get the server's MAX_FRAMES).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { DEFAULTS } from '../settings.js';
import { FRAME_LIMIT } from '../../core/formats/limits.js';
import { freePort, startServer, tempDataDir, rmrf, tinyBvh, upload } from './helpers.js';

test('the defaults admit a 10-minute take', () => {
  // two CMU-sized BVH files of 10 minutes at 120 fps: about 43 MB each (scripts/make-long-take.mjs)
  assert.ok(DEFAULTS.maxUploadMb >= 64, `${DEFAULTS.maxUploadMb} MB`);
  assert.equal(DEFAULTS.maxFrames, FRAME_LIMIT.default);
  assert.ok(DEFAULTS.maxFrames >= 10 * 60 * 120);
});

test('GET /api/limits states the settings; over MAX_FRAMES: 400 naming it; over MAX_UPLOAD_MB: 413', async () => {
  const dataDir = tempDataDir();
  const port = await freePort();
  const server = startServer({ PORT: String(port), DATA_DIR: dataDir, MAX_FRAMES: '100', MAX_UPLOAD_MB: '1' });
  const url = `http://127.0.0.1:${port}`;
  try {
    await server.ready;
    assert.deepEqual(await (await fetch(`${url}/api/limits`)).json(), { maxUploadMb: 1, maxFrames: 100 });

    const at = await upload(url, [{ name: 'at.bvh', bytes: tinyBvh(100) }]);
    assert.equal(at.res.status, 201, JSON.stringify(at.body));
    const over = await upload(url, [{ name: 'over.bvh', bytes: tinyBvh(101) }]);
    assert.equal(over.res.status, 400, JSON.stringify(over.body));
    assert.match(over.body.detail, /over\.bvh/);
    assert.match(over.body.detail, /has 101 frames, more than the limit of 100 frames \(the MAX_FRAMES setting\)/);

    const big = await upload(url, [{ name: 'big.bvh', bytes: tinyBvh(60000) }]); // about 1.4 MB
    assert.equal(big.res.status, 413, JSON.stringify(big.body));
    assert.equal(big.body.error, 'payload_too_large');
    assert.match(big.body.detail, /larger than the limit of 1 MB \(the server's MAX_UPLOAD_MB setting\)/);
  } finally {
    server.child.kill('SIGTERM');
    await server.exited;
    rmrf(dataDir);
  }
});

test('a bad MAX_FRAMES stops the server with its name', async () => {
  const dataDir = tempDataDir();
  const server = startServer({ PORT: String(await freePort()), DATA_DIR: dataDir, MAX_FRAMES: 'many' });
  server.ready.catch(() => {}); // it never gets ready: the exit is what is tested
  const { code } = await server.exited;
  rmrf(dataDir);
  assert.equal(code, 2);
  assert.match(server.output(), /MAX_FRAMES must be a non-negative number, got "many"/);
});

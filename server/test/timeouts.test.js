// Timeouts (issue 16): a client that drips an upload cannot hold a connection past the request
// timeout, a stalled one is dropped after the idle timeout, slow headers get a 408 in the API's
// error shape, and each drop removes the partial bytes; a request the server is still working
// on is not "idle". One address has a cap on concurrent uploads. Every client here talks to
// 127.0.0.1 and is bounded in time.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import net from 'node:net';
import { startApp, rmrf, tinyBvh, upload } from './helpers.js';
import { blobNames } from './stored.js';

const LIMITS = { requestTimeoutMs: 1500, headersTimeoutMs: 800, idleTimeoutMs: 700, maxUploadsPerClient: 2 };
const CLIENT_BOUND_MS = 8000; // no client below lives longer than this, whatever the server does
let s;
before(async () => {
  s = await startApp(LIMITS);
});
after(async () => {
  await s.close();
  rmrf(s.dataDir);
});

const BOUNDARY = 'duetDrip';
const HEAD =
  'POST /api/clips HTTP/1.1\r\nHost: 127.0.0.1\r\n' +
  `Content-Type: multipart/form-data; boundary=${BOUNDARY}\r\nTransfer-Encoding: chunked\r\n\r\n`;
const chunk = (text) => `${Buffer.byteLength(text).toString(16)}\r\n${text}\r\n`;
const PART =
  `--${BOUNDARY}\r\nContent-Disposition: form-data; name="f"; filename="drip.bvh"\r\n` +
  'Content-Type: application/octet-stream\r\n\r\n' +
  tinyBvh(2).toString().slice(0, 80);

/**
 * Opens a raw connection, writes `first`, then `drip()` every `everyMs` until the server closes
 * the connection or CLIENT_BOUND_MS passes. -> { closedAfterMs | null, response text }.
 */
function client(first, { everyMs = 0, drip = () => chunk('0') } = {}) {
  return new Promise((resolve) => {
    const t0 = Date.now();
    const sock = net.connect(new URL(s.url).port, '127.0.0.1');
    let response = '';
    let timer = null;
    const finish = (closedAfterMs) => {
      clearInterval(timer);
      clearTimeout(bound);
      sock.destroy();
      resolve({ closedAfterMs, response });
    };
    const bound = setTimeout(() => finish(null), CLIENT_BOUND_MS);
    sock.on('data', (d) => {
      response += d;
    });
    sock.on('error', () => {});
    sock.on('close', () => finish(Date.now() - t0));
    sock.on('connect', () => {
      sock.write(first);
      if (everyMs)
        timer = setInterval(() => {
          if (sock.writable) sock.write(drip());
        }, everyMs);
    });
  });
}

const tempFiles = async () => (await blobNames(s.dataDir, 'clips')).filter((n) => n.startsWith('.tmp-'));
async function noTempFilesSoon() {
  for (let i = 0; i < 40 && (await tempFiles()).length; i++) await new Promise((r) => setTimeout(r, 50));
  return tempFiles();
}
const rowCount = async () => (await s.app.store.q.allClipShas()).size;

test('an upload dripping a byte every 100 ms is cut at the request timeout; its bytes are removed', async (t) => {
  const rows = await rowCount();
  const r = await client(HEAD + chunk(PART), { everyMs: 100, drip: () => chunk('0') });
  t.diagnostic(`dripping upload closed after ${r.closedAfterMs} ms; answer ${r.response.split('\r\n')[0] || 'none'}`);
  assert.notEqual(r.closedAfterMs, null, `the server kept the dripping upload open for ${CLIENT_BOUND_MS} ms`);
  assert.ok(
    r.closedAfterMs >= LIMITS.requestTimeoutMs - 100 && r.closedAfterMs < LIMITS.requestTimeoutMs + 1500,
    `closed after ${r.closedAfterMs} ms (request timeout ${LIMITS.requestTimeoutMs} ms)`,
  );
  if (r.response) {
    // when it answers, it answers in the API's shape
    assert.match(r.response, /^HTTP\/1\.1 408/);
    assert.deepEqual(Object.keys(JSON.parse(r.response.slice(r.response.indexOf('\r\n\r\n') + 4))), [
      'error',
      'detail',
    ]);
  }
  assert.deepEqual(await noTempFilesSoon(), [], 'no partial bytes left');
  assert.equal(await rowCount(), rows, 'no clip row');
});

test('a stalled upload (nothing sent after the first bytes) is dropped at the idle timeout', async (t) => {
  const r = await client(HEAD + chunk(PART));
  t.diagnostic(`stalled upload dropped after ${r.closedAfterMs} ms`);
  assert.notEqual(r.closedAfterMs, null, 'the stalled upload was never dropped');
  assert.ok(
    r.closedAfterMs >= LIMITS.idleTimeoutMs - 100 && r.closedAfterMs < LIMITS.requestTimeoutMs + 1000,
    `dropped after ${r.closedAfterMs} ms (idle timeout ${LIMITS.idleTimeoutMs} ms)`,
  );
  assert.deepEqual(await noTempFilesSoon(), [], 'no partial bytes left');
});

test('headers dripped in slowly get a 408 { error, detail } at the headers timeout', async () => {
  let n = 0;
  const r = await client('GET /api/health HTTP/1.1\r\nHost: 127.0.0.1\r\n', {
    everyMs: 100,
    drip: () => `X-Slow-${n++}: 1\r\n`,
  });
  assert.notEqual(r.closedAfterMs, null, 'the slow headers held the connection');
  assert.ok(r.closedAfterMs < LIMITS.headersTimeoutMs + 1500, `closed after ${r.closedAfterMs} ms`);
  assert.match(r.response, /^HTTP\/1\.1 408 /);
  const body = JSON.parse(r.response.slice(r.response.indexOf('\r\n\r\n') + 4));
  assert.equal(body.error, 'timeout');
  assert.equal(typeof body.detail, 'string');
});

test('one address may have only maxUploadsPerClient uploads in flight (429 too_many_uploads)', async () => {
  // Two uploads that stay open (dripping, until the request timeout ends them).
  const held = [0, 1].map(() => client(HEAD + chunk(PART), { everyMs: 100 }));
  await new Promise((r) => setTimeout(r, 300));
  const refused = await upload(s.url, [{ name: 'third.bvh', bytes: tinyBvh(2) }]);
  assert.equal(refused.res.status, 429);
  assert.equal(refused.body.error, 'too_many_uploads');
  assert.equal(typeof refused.body.detail, 'string');
  await Promise.all(held);
  // The server lets go of a timed-out socket within a second of answering it.
  let ok;
  for (let i = 0; i < 30 && ok?.res.status !== 201; i++) {
    if (i) await new Promise((r) => setTimeout(r, 100));
    ok = await upload(s.url, [{ name: 'fourth.bvh', bytes: tinyBvh(2) }]);
  }
  assert.equal(ok.res.status, 201, 'the slots are free again once those uploads end');
});

test('a request being worked on longer than the idle timeout is answered, not dropped', async () => {
  const slow = await startApp({
    ...LIMITS,
    readClipFile: async (bytes, name) => {
      await new Promise((r) => setTimeout(r, LIMITS.idleTimeoutMs * 2)); // a long read: no bytes move
      const { readClipFile } = await import('../../core/formats/read-clip.js');
      return readClipFile(bytes, name);
    },
  });
  try {
    const { res, body } = await upload(slow.url, [{ name: 'slow-read.bvh', bytes: tinyBvh(2) }]);
    assert.equal(res.status, 201, JSON.stringify(body));
  } finally {
    await slow.close();
    rmrf(slow.dataDir);
  }
});

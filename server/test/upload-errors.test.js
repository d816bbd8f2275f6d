// Refused uploads: malformed files (400 with the reader's file name and line), unknown types
// (415), too large (413, also a 100 MiB stream), path-like names, all-or-nothing multi-file
// uploads, rate limits. Nothing refused leaves a file or a row behind.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import http from 'node:http';
import { randomBytes } from 'node:crypto';
import { startApp, upload, cmuTakes, rmrf, tinyBvh, getJson } from './helpers.js';
import { blobNames, hasBlob } from './stored.js';

const takes = cmuTakes();
let s; // default limits (64 MB)
let small; // MAX_UPLOAD_MB = 1

before(async () => {
  s = await startApp();
  small = await startApp({ maxUploadMb: 1 });
});
after(async () => {
  await s.close();
  await small.close();
  rmrf(s.dataDir);
  rmrf(small.dataDir);
});

function clipFiles(dataDir) {
  return blobNames(dataDir, 'clips');
}
async function clipRows(server) {
  return (await server.app.store.q.allClipShas()).size;
}

async function assertRefused(server, files, status, error, check) {
  const filesBefore = (await clipFiles(server.dataDir)).length;
  const rowsBefore = await clipRows(server);
  const { res, body } = await upload(server.url, files);
  assert.equal(res.status, status, JSON.stringify(body));
  assert.equal(body.error, error);
  assert.equal(typeof body.detail, 'string');
  assert.equal(body.stack, undefined);
  assert.match(res.headers.get('content-type'), /^application\/json/);
  check?.(body);
  assert.equal((await clipFiles(server.dataDir)).length, filesBefore, 'no file left behind');
  assert.equal(await clipRows(server), rowsBefore, 'no row left behind');
}

test("a truncated BVH is refused with 400 and the reader's file name and line", async () => {
  const t = takes[0];
  const cut = t.bytes.subarray(0, Math.floor(t.bytes.length / 2));
  await assertRefused(s, [{ name: 'cut.bvh', bytes: cut }], 400, 'malformed_file', (body) => {
    assert.match(body.detail, /cut\.bvh/);
    assert.equal(body.file, 'cut.bvh');
    assert.ok(Number.isInteger(body.line) && body.line > 0, `line ${body.line}`);
    assert.match(body.detail, new RegExp(String(body.line)));
  });
  // Cut inside the hierarchy too.
  await assertRefused(s, [{ name: 'head.bvh', bytes: t.bytes.subarray(0, 500) }], 400, 'malformed_file', (body) =>
    assert.match(body.detail, /head\.bvh/),
  );
});

test('random bytes named .bvh are refused with 400', async () => {
  await assertRefused(s, [{ name: 'noise.bvh', bytes: randomBytes(64 * 1024) }], 400, 'malformed_file', (body) =>
    assert.match(body.detail, /noise\.bvh/),
  );
  await assertRefused(
    s,
    [{ name: 'text.bvh', bytes: Buffer.from('hello world\n'.repeat(100)) }],
    400,
    'malformed_file',
  );
});

test('an FBX header followed by garbage is refused with 400', async () => {
  const head = Buffer.from('Kaydara FBX Binary  \x00\x1a\x00\xe8\x1c\x00\x00', 'latin1');
  const bytes = Buffer.concat([head, randomBytes(8192)]);
  await assertRefused(s, [{ name: 'broken.fbx', bytes }], 400, 'malformed_file', (body) =>
    assert.match(body.detail, /broken\.fbx/),
  );
});

test('a wrong extension is refused with 415', async () => {
  await assertRefused(s, [{ name: 'notes.txt', bytes: Buffer.from('hi') }], 415, 'unsupported_format', (body) =>
    assert.match(body.detail, /notes\.txt/),
  );
  // A real BVH under the wrong name too: the extension decides.
  await assertRefused(s, [{ name: '18_01.bvh.txt', bytes: takes[0].bytes }], 415, 'unsupported_format');
});

test('one bad file refuses the whole upload (nothing of it is stored)', async () => {
  await assertRefused(
    s,
    [
      { name: 'good.bvh', bytes: takes[0].bytes },
      { name: 'bad.bvh', bytes: Buffer.from('HIERARCHY\nROOT') },
    ],
    400,
    'malformed_file',
    (body) => assert.match(body.detail, /bad\.bvh/),
  );
});

test('a path-like file name is metadata only; the file is stored under its hash', async () => {
  const { res, body } = await upload(s.url, [{ name: '../../etc/passwd.bvh', bytes: tinyBvh(3) }]);
  assert.equal(res.status, 201, JSON.stringify(body));
  const c = body.clips[0];
  assert.doesNotMatch(c.name, /[/\\]/, 'no path separators in the kept name');
  assert.match(c.name, /passwd\.bvh$/);
  const meta = (await getJson(`${s.url}/api/clips/${c.id}`)).body;
  assert.ok(await hasBlob(s.dataDir, 'clips', meta.sha256));
  assert.ok(!fs.existsSync(path.join(s.dataDir, '..', 'etc', 'passwd.bvh')));
  assert.ok(!(await hasBlob(s.dataDir, 'clips', c.name)));
  const back = await fetch(`${s.url}/api/clips/${c.id}/file`);
  assert.ok(Buffer.from(await back.arrayBuffer()).equals(tinyBvh(3)));
  // Backslashes and control characters are dropped too.
  const w = await upload(s.url, [{ name: '..\\..\\win\u0007dows.bvh', bytes: tinyBvh(4) }]);
  assert.equal(w.res.status, 201);
  assert.equal(w.body.clips[0].name, 'windows.bvh');
});

test('an upload over MAX_UPLOAD_MB answers 413 (limit 1 MB) and a smaller one still works', async () => {
  const big = Buffer.concat([takes[0].bytes, Buffer.alloc(1024 * 1024, 0x20)]); // > 1 MiB
  await assertRefused(small, [{ name: 'big.bvh', bytes: big }], 413, 'payload_too_large', (body) =>
    assert.match(body.detail, /1 MB/),
  );
  // Several files that are each small but together over the limit.
  const parts = Array.from({ length: 6 }, (_, i) => ({ name: `p${i}.bvh`, bytes: takes[i % takes.length].bytes }));
  assert.ok(parts.reduce((n, p) => n + p.bytes.length, 0) > 1024 * 1024);
  await assertRefused(small, parts, 413, 'payload_too_large');
  const ok = await upload(small.url, [{ name: takes[0].name, bytes: takes[0].bytes }]);
  assert.equal(ok.res.status, 201);
});

test('a 100 MiB streamed upload (no Content-Length) gets 413 before it is all sent', async () => {
  const { port } = new URL(s.url);
  const boundary = 'duetTestBoundary7c1d';
  const req = http.request({
    host: '127.0.0.1',
    port,
    method: 'POST',
    path: '/api/clips',
    headers: { 'content-type': `multipart/form-data; boundary=${boundary}` }, // chunked
  });
  const answer = new Promise((resolve, reject) => {
    req.on('response', (res) => {
      let text = '';
      res.setEncoding('utf8');
      res.on('data', (d) => (text += d));
      res.on('end', () => resolve({ status: res.statusCode, body: JSON.parse(text) }));
    });
    req.on('error', reject);
  });
  const MiB = Buffer.alloc(1024 * 1024, 0x20);
  let sentMiB = 0;
  let answered = false;
  answer.finally(() => (answered = true)).catch(() => {});
  req.write(
    `--${boundary}\r\nContent-Disposition: form-data; name="f"; filename="huge.bvh"\r\n` +
      'Content-Type: application/octet-stream\r\n\r\n',
  );
  const pump = (async () => {
    while (sentMiB < 100 && !answered) {
      sentMiB++;
      // Once answered, Node's client stops forwarding 'drain': wait for either.
      if (!req.write(MiB))
        await new Promise((r) => {
          req.once('drain', r);
          answer.finally(r).catch(() => {});
        });
    }
    if (!answered) req.end(`\r\n--${boundary}--\r\n`);
  })();
  const t0 = Date.now();
  const { status, body } = await answer;
  await pump;
  req.destroy();
  assert.equal(status, 413);
  assert.equal(body.error, 'payload_too_large');
  assert.ok(sentMiB < 100, `answered after ${sentMiB} MiB; expected before the whole 100 MiB`);
  assert.ok(Date.now() - t0 < 30_000);
  assert.deepEqual(
    (await clipFiles(s.dataDir)).filter((n) => n.startsWith('.tmp-')),
    [],
    'temp file removed',
  );
  const health = await getJson(`${s.url}/api/health`);
  assert.equal(health.body.ok, true, 'server still answers');
});

test('a declared Content-Length over the limit is refused before reading the body', async () => {
  const big = Buffer.alloc(3 * 1024 * 1024, 0x41);
  const { res, body } = await upload(small.url, [{ name: 'declared.bvh', bytes: big }]);
  assert.equal(res.status, 413);
  assert.equal(body.error, 'payload_too_large');
});

test('not multipart -> 415; multipart without a file -> 400', async () => {
  const res = await fetch(`${s.url}/api/clips`, {
    method: 'POST',
    headers: { 'content-type': 'application/json' },
    body: '{}',
  });
  assert.equal(res.status, 415);
  assert.equal((await res.json()).error, 'unsupported_media_type');
  const form = new FormData();
  form.append('note', 'no file here');
  const r2 = await fetch(`${s.url}/api/clips`, { method: 'POST', body: form });
  assert.equal(r2.status, 400);
  assert.equal((await r2.json()).error, 'no_file');
  const r3 = await fetch(`${s.url}/api/clips`, {
    method: 'POST',
    headers: { 'content-type': 'multipart/form-data; boundary=zz' },
    body: '--zz\r\nbroken',
  });
  assert.ok(r3.status >= 400 && r3.status < 500, `status ${r3.status}`);
  assert.equal(typeof (await r3.json()).error, 'string');
});

test('writes are rate limited per IP (429 JSON); reads are not', async () => {
  const limited = await startApp({ writeRateLimit: { max: 3, timeWindowMs: 60_000 } });
  try {
    const statuses = [];
    for (let i = 0; i < 4; i++)
      statuses.push((await upload(limited.url, [{ name: 't.bvh', bytes: tinyBvh(2) }])).res.status);
    assert.deepEqual(statuses, [201, 201, 201, 429]);
    const { res, body } = await upload(limited.url, [{ name: 't.bvh', bytes: tinyBvh(2) }]);
    assert.equal(res.status, 429);
    assert.equal(body.error, 'rate_limited');
    assert.ok(res.headers.get('retry-after'));
    // DELETE counts as a write too.
    const del = await fetch(`${limited.url}/api/clips/AAAAAAAAAAAAAAAAAAAAAA`, { method: 'DELETE' });
    assert.equal(del.status, 429);
    for (let i = 0; i < 10; i++) assert.equal((await fetch(`${limited.url}/api/health`)).status, 200);
  } finally {
    await limited.close();
    rmrf(limited.dataDir);
  }
});

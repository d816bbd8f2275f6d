// One error shape on the whole API (issue 16): { error, detail } with the right status for a
// body longer than its Content-Length, an oversized chunked upload (413, not a reset), damaged
// and truncated FBX files (no parser internals), an exception inside the reader, 404s, bad
// JSON, schema failures and oversized headers.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import net from 'node:net';
import path from 'node:path';
import { startApp, upload, rmrf, tinyBvh, repoRoot, cmuTakes } from './helpers.js';

const MAX_MB = 1;
const fbxPath = path.join(repoRoot, 'tests', 'fixtures', 'fbx', 'demo-duet.fbx');
let s;
let boom; // set to make the injected reader throw like a bug inside it
before(async () => {
  const { readClipFile } = await import('../../core/formats/read-clip.js');
  s = await startApp({
    maxUploadMb: MAX_MB,
    readClipFile: (bytes, name) => (boom ? boom() : readClipFile(bytes, name)),
  });
});
after(async () => {
  await s.close();
  rmrf(s.dataDir);
});

/** Exactly { error, detail } (plus `extra` keys), both strings, no stack or source path. */
function assertShape(body, status, error, extra = []) {
  assert.deepEqual(Object.keys(body).sort(), ['detail', 'error', ...extra].sort(), JSON.stringify(body));
  assert.equal(typeof body.detail, 'string');
  if (error) assert.equal(body.error, error, `${status}: ${JSON.stringify(body)}`);
  assert.doesNotMatch(JSON.stringify(body), /\bat \S+ \(|\.js:\d+|\/work\/|node_modules/, 'no stack or path');
}

/** Raw bytes to the server; every HTTP response read back: [{ status, body }]. */
function rawExchange(bytes, ms = 1500) {
  return new Promise((resolve) => {
    const sock = net.connect(new URL(s.url).port, '127.0.0.1');
    let text = '';
    const done = () => {
      clearTimeout(bound);
      const out = [];
      const re = /HTTP\/1\.1 (\d{3})[^]*?content-length: (\d+)\r\n[^]*?\r\n\r\n/gi;
      let m;
      while ((m = re.exec(text))) {
        const raw = text.slice(re.lastIndex, re.lastIndex + Number(m[2]));
        out.push({ status: Number(m[1]), raw, body: raw.startsWith('{') ? JSON.parse(raw) : null });
        re.lastIndex += Number(m[2]);
      }
      resolve(out);
    };
    const bound = setTimeout(() => sock.destroy(), ms);
    sock.setEncoding('latin1');
    sock.on('data', (d) => {
      text += d;
    });
    sock.on('error', () => {});
    sock.on('close', done);
    sock.write(bytes);
  });
}

test('a body longer than its Content-Length: the request is answered, then the extra bytes get a 400', async () => {
  const json = '{"scene":{"clips":["AAAAAAAAAAAAAAAAAAAAAA"]}}';
  const rs = await rawExchange(
    `POST /api/shares HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n` +
      `Content-Length: ${json.length}\r\n\r\n${json}{"and": "more bytes than declared"}\r\n\r\n`,
  );
  assert.equal(rs.length, 2, JSON.stringify(rs));
  assert.equal(rs[0].status, 404);
  assertShape(rs[0].body, 404, 'clip_not_found');
  assert.equal(rs[1].status, 400);
  assertShape(rs[1].body, 400, 'bad_request');
});

test('bytes past a request arriving while a download is streamed: the download completes, then a 400', async () => {
  const take = cmuTakes()[0];
  const { body } = await upload(s.url, [{ name: take.name, bytes: take.bytes }]);
  const id = body.clips[0].id;
  const rs = await rawExchange(
    `GET /api/clips/${id}/file HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\nNOT HTTP AT ALL\r\n\r\n`,
    4000,
  );
  assert.equal(rs.length, 2, rs.map((r) => r.status).join(', '));
  assert.equal(rs[0].status, 200);
  assert.ok(Buffer.from(rs[0].raw, 'latin1').equals(take.bytes), 'the whole file, byte for byte');
  assert.equal(rs[1].status, 400);
  assertShape(rs[1].body, 400, 'bad_request');
});

test('an oversized chunked upload gets 413, not a reset (well-formed, and cut off mid-part)', async () => {
  for (const [mb, closed] of [
    [1.5, true],
    [8, true],
    [3, false],
  ]) {
    const head = new TextEncoder().encode(
      '--B\r\nContent-Disposition: form-data; name="f"; filename="big.bvh"\r\n\r\n',
    );
    let sent = 0;
    let stage = 0;
    const body = new ReadableStream({
      pull(c) {
        if (stage === 0) {
          stage = 1;
          c.enqueue(head);
          return;
        }
        if (sent < mb * 1024 * 1024) {
          sent += 65536;
          c.enqueue(new Uint8Array(65536).fill(0x31));
          return;
        }
        if (closed && stage === 1) {
          stage = 2;
          c.enqueue(new TextEncoder().encode('\r\n--B--\r\n'));
          return;
        }
        c.close();
      },
    });
    const res = await fetch(`${s.url}/api/clips`, {
      method: 'POST',
      body,
      duplex: 'half',
      headers: { 'content-type': 'multipart/form-data; boundary=B' },
    });
    assert.equal(res.status, 413, `${mb} MB, ${closed ? 'closed' : 'cut off'}`);
    assertShape(await res.json(), 413, 'payload_too_large');
  }
});

test("a truncated or damaged FBX is 400 malformed_file without the parser's internals", async () => {
  const fbx = fs.readFileSync(fbxPath);
  // Single bytes that make three.js's loader fail inside DataView, a typed array and zlib.
  const damaged = [
    [168359, 154],
    [9245, 88],
    [185517, 203],
  ].map(([at, v]) => {
    const b = Buffer.from(fbx);
    b[at] = v;
    return b;
  });
  const truncated = [0.02, 0.3, 0.77].map((f) => fbx.subarray(0, Math.floor(fbx.length * f)));
  for (const bytes of [...damaged, ...truncated]) {
    const { res, body } = await upload(s.url, [{ name: 'duet.fbx', bytes }]);
    assert.equal(res.status, 400, JSON.stringify(body));
    assertShape(body, 400, 'malformed_file', ['file', 'line']);
    assert.match(body.detail, /^duet\.fbx: /);
    assert.doesNotMatch(body.detail, /DataView|typed array|invalid distance|Offset|undefined|THREE/, body.detail);
  }
});

test('an exception inside the reader is a 400 about the file, not a 500 with its message', async () => {
  boom = () => {
    throw new TypeError("Cannot read properties of undefined (reading 'joints') in parseHierarchy");
  };
  try {
    const { res, body } = await upload(s.url, [{ name: 'odd.bvh', bytes: tinyBvh() }]);
    assert.equal(res.status, 400);
    assertShape(body, 400, 'malformed_file', ['file', 'line']);
    assert.match(body.detail, /odd\.bvh: could not be read as a BVH file/);
    assert.doesNotMatch(body.detail, /Cannot read|parseHierarchy/);
  } finally {
    boom = null;
  }
});

test('404s, bad JSON, wrong content types, schema failures and huge headers share the shape', async () => {
  const cases = [
    ['GET', '/api/nothing', null, {}, 404, 'not_found'],
    ['DELETE', '/api/clips', null, {}, 404, 'not_found'],
    ['GET', '/api/clips/AAAAAAAAAAAAAAAAAAAAAA', null, {}, 404, 'not_found'],
    ['GET', '/api/clips/..%2f..%2fetc', null, {}, 404, 'not_found'],
    ['GET', '/api/shares/AAAAAAAAAAAAAAAAAAAAAA/result', null, {}, 404, 'not_found'],
    ['POST', '/api/shares', '{"scene":', { 'content-type': 'application/json' }, 400, 'bad_request'],
    ['POST', '/api/shares', '', { 'content-type': 'application/json' }, 400, 'bad_request'],
    ['POST', '/api/shares', 'scene=1', { 'content-type': 'text/plain' }, 415, 'unsupported_media_type'],
    ['POST', '/api/shares', '{"scene":{}}', { 'content-type': 'application/json' }, 400, 'invalid_share'],
    ['POST', '/api/clips', '{}', { 'content-type': 'application/json' }, 415, 'unsupported_media_type'],
    ['GET', '/api/health', null, { 'x-big': 'x'.repeat(20 * 1024) }, 431, 'headers_too_large'],
  ];
  for (const [method, url, body, headers, status, error] of cases) {
    if (status === 431) {
      const big = headers['x-big'].repeat(4);
      const [r] = await rawExchange(`GET ${url} HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Big: ${big}\r\n\r\n`);
      assert.equal(r?.status, 431);
      assertShape(r.body, 431, error);
      continue;
    }
    const res = await fetch(`${s.url}${url}`, { method, body, headers });
    assert.equal(res.status, status, `${method} ${url}`);
    assert.match(res.headers.get('content-type'), /^application\/json/);
    assertShape(await res.json(), status, error);
  }
});

// Headers on every response (cross-origin isolation, CSP), health, the static app and its
// cache rules, the SPA route, the 503 without a build, JSON 404s.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { startApp, tempDataDir, rmrf, getJson } from './helpers.js';
import { VERSION } from '../app.js';

const ISOLATION = {
  'cross-origin-opener-policy': 'same-origin',
  'cross-origin-embedder-policy': 'require-corp',
  'cross-origin-resource-policy': 'same-origin',
};

function assertIsolated(res, what) {
  for (const [k, v] of Object.entries(ISOLATION)) assert.equal(res.headers.get(k), v, `${what}: ${k}`);
  const csp = res.headers.get('content-security-policy') || '';
  assert.match(csp, /default-src 'self'/, `${what}: CSP default-src`);
  assert.match(csp, /script-src 'self' 'wasm-unsafe-eval'(;|$)/, `${what}: CSP script-src`);
  assert.match(csp, /worker-src 'self' blob:(;|$)/, `${what}: CSP worker-src`);
  assert.match(csp, /img-src 'self' data: blob:(;|$)/, `${what}: CSP img-src`);
  assert.match(csp, /style-src 'self' 'unsafe-inline'(;|$)/, `${what}: CSP style-src`);
  assert.match(csp, /connect-src 'self'(;|$)/, `${what}: CSP connect-src`);
  assert.doesNotMatch(csp, /\*|https?:/, `${what}: CSP names no other origin`);
}

let built; // app with a fake build/web
let bare; // app without a build
let webDir;
const WASM = Buffer.from([0x00, 0x61, 0x73, 0x6d, 0x01, 0x00, 0x00, 0x00]);

before(async () => {
  webDir = tempDataDir();
  fs.mkdirSync(path.join(webDir, 'assets'));
  fs.writeFileSync(path.join(webDir, 'index.html'), '<!doctype html><title>Duet</title><div id="root"></div>');
  fs.writeFileSync(path.join(webDir, 'assets', 'index-Bx3k9_Qa.js'), 'console.log(1)');
  fs.writeFileSync(path.join(webDir, 'assets', 'solver-a1B2c3D4.wasm'), WASM);
  fs.writeFileSync(path.join(webDir, 'demo.json'), '{}');
  built = await startApp({ staticDir: webDir });
  bare = await startApp({ staticDir: path.join(webDir, 'does-not-exist') });
});

after(async () => {
  await built.close();
  await bare.close();
  rmrf(built.dataDir);
  rmrf(bare.dataDir);
  rmrf(webDir);
});

test('GET /api/health answers ok and the package version, with isolation headers', async () => {
  const { res, body } = await getJson(`${built.url}/api/health`);
  assert.equal(res.status, 200);
  assert.deepEqual(body, { ok: true, version: VERSION });
  assertIsolated(res, 'health');
});

test('index.html: served at / with no-cache and isolation headers', async () => {
  const res = await fetch(`${built.url}/`);
  assert.equal(res.status, 200);
  assert.match(res.headers.get('content-type'), /^text\/html/);
  assert.equal(res.headers.get('cache-control'), 'no-cache');
  assert.match(await res.text(), /<title>Duet<\/title>/);
  assertIsolated(res, '/');
});

test('content-hashed assets are immutable; .wasm is application/wasm', async () => {
  const js = await fetch(`${built.url}/assets/index-Bx3k9_Qa.js`);
  assert.equal(js.status, 200);
  assert.match(js.headers.get('cache-control'), /immutable/);
  assert.match(js.headers.get('cache-control'), /max-age=31536000/);
  assertIsolated(js, 'js asset');
  const wasm = await fetch(`${built.url}/assets/solver-a1B2c3D4.wasm`);
  assert.equal(wasm.status, 200);
  assert.equal(wasm.headers.get('content-type'), 'application/wasm');
  assert.match(wasm.headers.get('cache-control'), /immutable/);
  assert.deepEqual(Buffer.from(await wasm.arrayBuffer()), WASM);
  // A file outside /assets/ has no content hash: it must be revalidated.
  const demo = await fetch(`${built.url}/demo.json`);
  assert.equal(demo.status, 200);
  assert.equal(demo.headers.get('cache-control'), 'no-cache');
});

test('GET /s/:id serves index.html (the SPA route for shares)', async () => {
  const res = await fetch(`${built.url}/s/AAAAAAAAAAAAAAAAAAAAAA`);
  assert.equal(res.status, 200);
  assert.match(res.headers.get('content-type'), /^text\/html/);
  assert.equal(res.headers.get('cache-control'), 'no-cache');
  assert.match(await res.text(), /id="root"/);
  assertIsolated(res, '/s/:id');
});

test('unknown paths: JSON 404 with error and detail, isolation headers, no stack', async () => {
  for (const p of ['/nope.js', '/api/nope', '/assets/missing-abcdefgh.js']) {
    const { res, body } = await getJson(`${built.url}${p}`);
    assert.equal(res.status, 404, p);
    assert.equal(body.error, 'not_found', p);
    assert.equal(typeof body.detail, 'string', p);
    assert.equal(body.stack, undefined, p);
    assertIsolated(res, p);
  }
});

test('path traversal out of the static root is not served', async () => {
  const res = await fetch(`${built.url}/..%2f..%2fetc%2fpasswd`);
  assert.notEqual(res.status, 200);
  const text = await res.text();
  assert.doesNotMatch(text, /root:/);
});

test('without a build: / answers 503 JSON saying to run npm run build; the API still works', async () => {
  const { res, body } = await getJson(`${bare.url}/`);
  assert.equal(res.status, 503);
  assert.equal(body.error, 'not_built');
  assert.match(body.detail, /npm run build/);
  assertIsolated(res, '503');
  const share = await getJson(`${bare.url}/s/AAAAAAAAAAAAAAAAAAAAAA`);
  assert.equal(share.res.status, 503);
  const health = await getJson(`${bare.url}/api/health`);
  assert.equal(health.res.status, 200);
  assert.equal(health.body.ok, true);
});

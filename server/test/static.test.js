// The static route serves the built app (index.html, assets/) and what public/ adds (demo/,
// wasm/), and nothing else: not public's README, not the repository's files (issue 16).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';
import { startApp, tempDataDir, rmrf, repoRoot } from './helpers.js';

let s;
let webDir;
const repoReadme = fs.readFileSync(path.join(repoRoot, 'README.md'), 'utf8');

before(async () => {
  // build/web as Vite leaves it: the app, then public/ copied in (README.md included).
  webDir = tempDataDir();
  for (const [rel, text] of [
    ['index.html', '<!doctype html><title>Duet</title>'],
    ['assets/index-Bx3k9_Qa.js', 'console.log(1)'],
    ['demo/scene.json', '{"name":"demo"}'],
    ['wasm/duet.js', '// engine'],
    ['README.md', fs.readFileSync(path.join(repoRoot, 'public', 'README.md'))],
    ['demo/NOTES.MD', '# notes'],
  ]) {
    fs.mkdirSync(path.dirname(path.join(webDir, rel)), { recursive: true });
    fs.writeFileSync(path.join(webDir, rel), text);
  }
  s = await startApp({ staticDir: webDir });
});
after(async () => {
  await s.close();
  rmrf(s.dataDir);
  rmrf(webDir);
});

/** GET with the path exactly as written (fetch would resolve the dots first). */
function rawGet(rawPath) {
  return new Promise((resolve, reject) => {
    const req = http.request({ host: '127.0.0.1', port: new URL(s.url).port, path: rawPath, method: 'GET' }, (res) => {
      let body = '';
      res.setEncoding('utf8');
      res.on('data', (d) => {
        body += d;
      });
      res.on('end', () => resolve({ status: res.statusCode, body }));
    });
    req.on('error', reject);
    req.end();
  });
}

test('the app and the files public/ adds are served', async () => {
  for (const [p, text] of [
    ['/', 'Duet'],
    ['/assets/index-Bx3k9_Qa.js', 'console.log'],
    ['/demo/scene.json', 'demo'],
    ['/wasm/duet.js', 'engine'],
  ]) {
    const r = await rawGet(p);
    assert.equal(r.status, 200, p);
    assert.match(r.body, new RegExp(text), p);
  }
});

test('documentation and anything outside build/web answer 404 { error, detail }', async () => {
  const paths = [
    '/README.md',
    '/readme.md',
    '/demo/NOTES.MD',
    '/README.md?x=1',
    '/../README.md',
    '/%2e%2e/README.md',
    '/assets/..%2f..%2fREADME.md',
    '/..%2f..%2fpackage.json',
    '/../../package.json',
    '/server/README.md',
    '/%2e%2e/%2e%2e/server/app.js',
    '/.git/config',
  ];
  for (const p of paths) {
    const r = await rawGet(p);
    assert.ok(r.status === 404 || r.status === 403 || r.status === 400, `${p}: ${r.status}`);
    assert.ok(
      !r.body.includes(repoReadme.slice(0, 200)) &&
        !/Static files the web app serves/.test(r.body) &&
        !/"name": "duet"/.test(r.body) &&
        !/buildApp/.test(r.body),
      `${p} leaked a file`,
    );
    const body = JSON.parse(r.body);
    assert.deepEqual(Object.keys(body).sort(), ['detail', 'error'], p);
  }
});

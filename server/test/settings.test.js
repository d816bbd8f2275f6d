// Settings (issue 16): every one has a default in settings.js and an environment variable;
// main.js refuses a bad number by name and passes the values to the server it starts.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import net from 'node:net';
import path from 'node:path';
import { execFile } from 'node:child_process';
import { SETTINGS, DEFAULTS, settingsFromEnv } from '../settings.js';
import { repoRoot, freePort, startServer, tempDataDir, rmrf } from './helpers.js';

test('defaults without the environment, numbers and text from it, a bad number named', () => {
  assert.deepEqual(settingsFromEnv({}), DEFAULTS);
  const env = { REQUEST_TIMEOUT_MS: '5000', HOST: '127.0.0.1', MAX_UPLOADS_PER_CLIENT: '0', PARSE_WORKERS: '' };
  const got = settingsFromEnv(env);
  assert.equal(got.requestTimeoutMs, 5000);
  assert.equal(got.host, '127.0.0.1');
  assert.equal(got.maxUploadsPerClient, 0);
  assert.equal(got.parseWorkers, DEFAULTS.parseWorkers, 'empty means the default');
  assert.throws(() => settingsFromEnv({ IDLE_TIMEOUT_MS: 'soon' }), /IDLE_TIMEOUT_MS must be a non-negative number/);
  assert.throws(() => settingsFromEnv({ KEEP_ALIVE_TIMEOUT_MS: '-1' }), /KEEP_ALIVE_TIMEOUT_MS/);
  const names = Object.values(SETTINGS).map((s) => s.env);
  assert.equal(new Set(names).size, names.length, 'one variable per setting');
});

test('main.js exits 2 on a bad setting, and runs with the timeouts it was given', async () => {
  const unused = tempDataDir();
  const bad = await new Promise((resolve) => {
    execFile(
      process.execPath,
      [path.join(repoRoot, 'server', 'main.js')],
      { env: { ...process.env, REQUEST_TIMEOUT_MS: 'abc', DATA_DIR: unused }, timeout: 20_000 },
      (err, stdout, stderr) => resolve({ code: err?.code ?? 0, stderr }),
    );
  });
  rmrf(unused);
  assert.equal(bad.code, 2);
  assert.match(bad.stderr, /REQUEST_TIMEOUT_MS must be a non-negative number, got "abc"/);

  const dataDir = tempDataDir();
  const port = await freePort();
  const server = startServer({ PORT: String(port), DATA_DIR: dataDir, HEADERS_TIMEOUT_MS: '500' });
  try {
    await server.ready;
    const res = await fetch(`http://127.0.0.1:${port}/api/health`);
    assert.equal(res.status, 200);
    // The headers timeout it was given: a request line without headers is answered 408 soon.
    const t0 = Date.now();
    const answer = await new Promise((resolve) => {
      const sock = net.connect(port, '127.0.0.1', () => sock.write('GET /api/health HTTP/1.1\r\n'));
      let text = '';
      sock.on('data', (d) => {
        text += d;
      });
      sock.on('close', () => resolve(text));
      sock.on('error', () => {});
      setTimeout(() => sock.destroy(), 5000);
    });
    assert.match(answer, /^HTTP\/1\.1 408 /);
    assert.ok(Date.now() - t0 < 3000, `answered after ${Date.now() - t0} ms`);
  } finally {
    server.child.kill('SIGTERM');
    await server.exited;
    rmrf(dataDir);
  }
});

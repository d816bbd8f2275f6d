// A server killed (SIGKILL) in the middle of an upload loses only that upload: after a restart
// the clips folder and the database are clean and every earlier clip and share is intact.
// Also: the entry point honours PORT/HOST/DATA_DIR and exits cleanly on SIGTERM.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import http from 'node:http';
import { createHash } from 'node:crypto';
import Database from 'better-sqlite3';
import { cmuTakes, upload, rmrf, tempDataDir, getJson, freePort, startServer } from './helpers.js';

const takes = cmuTakes();
const sha = (b) => createHash('sha256').update(b).digest('hex');
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

test('SIGKILL mid-upload: restart is clean, earlier clips and shares intact; SIGTERM exits 0', async () => {
  const dataDir = tempDataDir();
  const port = await freePort();
  const url = `http://127.0.0.1:${port}`;
  const env = { PORT: String(port), DATA_DIR: dataDir, MAX_UPLOAD_MB: '64' };
  const clipsDir = path.join(dataDir, 'clips');
  let server = startServer(env);
  try {
    await server.ready;
    assert.match(server.output(), new RegExp(`listening on http://127\\.0\\.0\\.1:${port}`));
    const { res, body } = await upload(
      url,
      takes.slice(0, 2).map((t) => ({ name: t.name, bytes: t.bytes })),
    );
    assert.equal(res.status, 201);
    const earlier = body.clips;
    const shareRes = await fetch(`${url}/api/shares`, {
      method: 'POST',
      headers: { 'content-type': 'application/json' },
      body: JSON.stringify({
        scene: { clips: earlier.map((c) => c.id) },
        clipTokens: Object.fromEntries(earlier.map((c) => [c.id, c.token])),
      }),
    });
    assert.equal(shareRes.status, 201);
    const share = await shareRes.json();

    // A large, slow upload: the start of a real take, then more bytes trickling in.
    const boundary = 'duetKillBoundary';
    const req = http.request({
      host: '127.0.0.1',
      port,
      method: 'POST',
      path: '/api/clips',
      headers: { 'content-type': `multipart/form-data; boundary=${boundary}` },
    });
    req.on('error', () => {}); // the server dies under it
    req.write(`--${boundary}\r\nContent-Disposition: form-data; name="f"; filename="slow.bvh"\r\n\r\n`);
    req.write(takes[2].bytes);
    let tempSeen = null;
    for (let i = 0; i < 200 && !tempSeen; i++) {
      req.write(Buffer.alloc(256 * 1024, 0x20));
      await sleep(25);
      const tmp = fs.readdirSync(clipsDir).find((n) => n.startsWith('.tmp-'));
      if (tmp && fs.statSync(path.join(clipsDir, tmp)).size > 0) tempSeen = tmp;
    }
    assert.ok(tempSeen, 'the upload was being written to a temp file when the server was killed');
    server.child.kill('SIGKILL');
    const { signal } = await server.exited;
    assert.equal(signal, 'SIGKILL');
    req.destroy();
    assert.ok(fs.existsSync(path.join(clipsDir, tempSeen)), 'the kill left the temp file behind');

    server = startServer(env);
    await server.ready;
    assert.deepEqual(
      fs.readdirSync(clipsDir).sort(),
      earlier.map((_, i) => sha(takes[i].bytes)).sort(),
      'only the earlier clips remain in the clips folder',
    );
    const db = new Database(path.join(dataDir, 'duet.sqlite'), { readonly: true, fileMustExist: true });
    try {
      const rows = db.prepare('SELECT id, sha256, name FROM clips ORDER BY name').all();
      assert.deepEqual(rows.map((r) => r.id).sort(), earlier.map((c) => c.id).sort());
      assert.equal(db.prepare('PRAGMA integrity_check').get().integrity_check, 'ok');
      assert.equal(db.prepare('SELECT COUNT(*) AS n FROM shares').get().n, 1);
    } finally {
      db.close();
    }
    for (const [i, c] of earlier.entries()) {
      const file = await fetch(`${url}/api/clips/${c.id}/file`);
      assert.equal(file.status, 200);
      assert.ok(Buffer.from(await file.arrayBuffer()).equals(takes[i].bytes), `${c.name} intact`);
    }
    const back = await getJson(`${url}/api/shares/${share.id}`);
    assert.equal(back.res.status, 200);
    assert.deepEqual(
      back.body.scene.clips,
      earlier.map((c) => c.id),
    );
    // The same upload now works.
    const again = await upload(url, [{ name: takes[2].name, bytes: takes[2].bytes }]);
    assert.equal(again.res.status, 201);

    server.child.kill('SIGTERM');
    const end = await server.exited;
    assert.equal(end.code, 0, `graceful exit on SIGTERM:\n${server.output()}`);
  } finally {
    if (server.child.exitCode === null && server.child.signalCode === null) server.child.kill('SIGKILL');
    rmrf(dataDir);
  }
});

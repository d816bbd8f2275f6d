// Restart keeps every clip and share; startup removes what a crash can leave (temp files,
// durable bytes whose row was never written) and nothing else.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createHash } from 'node:crypto';
import { startApp, upload, cmuTakes, rmrf, getJson, tempDataDir, tinyBvh } from './helpers.js';
import { putBlob, blobNames } from './stored.js';

const takes = cmuTakes();
const sha = (b) => createHash('sha256').update(b).digest('hex');

test('close and rebuild on the same DATA_DIR: clips, bytes, shares and tokens survive', async () => {
  const dataDir = tempDataDir();
  try {
    let s = await startApp({ dataDir });
    const { res, body } = await upload(
      s.url,
      takes.map((t) => ({ name: t.name, bytes: t.bytes })),
    );
    assert.equal(res.status, 201);
    const clips = body.clips;
    const result = Buffer.from(new Float32Array([1.5, -2.25, 3.125, 4]).buffer);
    const shareRes = await fetch(`${s.url}/api/shares`, {
      method: 'POST',
      headers: { 'content-type': 'application/json' },
      body: JSON.stringify({
        scene: { clips: [clips[0].id, clips[1].id] },
        settings: { k: 1 },
        edits: [],
        clipTokens: { [clips[0].id]: clips[0].token, [clips[1].id]: clips[1].token },
        result: { encoding: 'f32-base64', frames: 1, data: result.toString('base64') },
      }),
    });
    assert.equal(shareRes.status, 201);
    const share = await shareRes.json();
    await s.close();

    s = await startApp({ dataDir });
    try {
      for (const [i, c] of clips.entries()) {
        const meta = await getJson(`${s.url}/api/clips/${c.id}`);
        assert.equal(meta.res.status, 200, c.name);
        assert.equal(meta.body.name, takes[i].name);
        assert.equal(meta.body.frames, c.frames);
        const file = await fetch(`${s.url}/api/clips/${c.id}/file`);
        assert.ok(Buffer.from(await file.arrayBuffer()).equals(takes[i].bytes), `${c.name} bytes`);
      }
      const back = await getJson(`${s.url}/api/shares/${share.id}`);
      assert.equal(back.res.status, 200);
      assert.deepEqual(Buffer.from(back.body.result.data, 'base64'), result);
      assert.deepEqual(back.body.settings, { k: 1 });
      // The owner token still works after a restart (only its hash was stored).
      const last = clips.at(-1);
      const del = await fetch(`${s.url}/api/clips/${last.id}`, {
        method: 'DELETE',
        headers: { authorization: `Bearer ${last.token}` },
      });
      assert.equal(del.status, 200);
      // ...and so does the share's.
      const gone = await fetch(`${s.url}/api/shares/${share.id}`, {
        method: 'DELETE',
        headers: { 'x-share-token': share.token },
      });
      assert.equal(gone.status, 200);
      assert.equal((await fetch(`${s.url}/api/shares/${share.id}`)).status, 404);
    } finally {
      await s.close();
    }
  } finally {
    rmrf(dataDir);
  }
});

test('startup removes stray temp files and unreferenced bytes, keeps referenced ones', async () => {
  const dataDir = tempDataDir();
  try {
    let s = await startApp({ dataDir });
    const { body } = await upload(s.url, [{ name: takes[0].name, bytes: takes[0].bytes }]);
    const c = body.clips[0];
    await s.close();

    await putBlob(dataDir, 'clips', '.tmp-12345-deadbeef', 'half an upload');
    await putBlob(dataDir, 'clips', 'a'.repeat(64), 'durable bytes whose row never got written');
    await putBlob(dataDir, 'shares', '.tmp-1-2', 'x');
    await putBlob(dataDir, 'shares', 'orphan.f32', 'x');

    s = await startApp({ dataDir });
    try {
      assert.deepEqual(await blobNames(dataDir, 'clips'), [sha(takes[0].bytes)]);
      assert.deepEqual(await blobNames(dataDir, 'shares'), []);
      const file = await fetch(`${s.url}/api/clips/${c.id}/file`);
      assert.ok(Buffer.from(await file.arrayBuffer()).equals(takes[0].bytes));
    } finally {
      await s.close();
    }
  } finally {
    rmrf(dataDir);
  }
});

test('close() returns promptly after downloads (idle keep-alive connections are closed)', async () => {
  const s = await startApp();
  try {
    // A small file: the client has every byte before the server's stream has ended, so the
    // connection is still busy when close() starts and only goes idle afterwards.
    const { body } = await upload(s.url, [{ name: 'small.bvh', bytes: tinyBvh(2) }]);
    await (await fetch(`${s.url}/api/clips/${body.clips[0].id}/file`)).arrayBuffer();
    const t0 = Date.now();
    await Promise.race([s.close(), new Promise((r) => setTimeout(r, 5000))]);
    assert.ok(Date.now() - t0 < 3000, `close took ${Date.now() - t0} ms`);
    assert.equal(s.app.server.listening, false);
  } finally {
    s.app.server.closeAllConnections();
    rmrf(s.dataDir);
  }
});

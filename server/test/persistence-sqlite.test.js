// The embedded store's own history: a SQLite data folder made before shares had owner tokens
// opens (the column is added). Embedded store only (scripts/test.mjs leaves it out of server-pg,
// whose schema starts at migration 1 with the column).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import Database from 'better-sqlite3';
import { startApp, upload, rmrf, getJson, tempDataDir, tinyBvh } from './helpers.js';

test('a data folder from before share tokens opens: its shares read, cannot be deleted, new ones can', async () => {
  const dataDir = tempDataDir();
  try {
    const old = new Database(path.join(dataDir, 'duet.sqlite'));
    old.exec(`CREATE TABLE shares (id TEXT PRIMARY KEY, doc TEXT NOT NULL, result_file TEXT, result_bytes INTEGER,
      created_at TEXT NOT NULL)`);
    old
      .prepare('INSERT INTO shares VALUES (?, ?, NULL, NULL, ?)')
      .run(
        'OldShareOldShareOldSh',
        JSON.stringify({ scene: { clips: [] }, settings: {}, edits: [], result: null }),
        'then',
      );
    old.close();
    const s = await startApp({ dataDir });
    try {
      const back = await getJson(`${s.url}/api/shares/OldShareOldShareOldSh`);
      assert.equal(back.res.status, 200);
      const del = await fetch(`${s.url}/api/shares/OldShareOldShareOldSh`, {
        method: 'DELETE',
        headers: { 'x-share-token': 'guess' },
      });
      assert.equal(del.status, 403);
      assert.match((await del.json()).detail, /before shares had owner tokens/);
      const { body } = await upload(s.url, [{ name: 'a.bvh', bytes: tinyBvh() }]);
      const c = body.clips[0];
      const made = await fetch(`${s.url}/api/shares`, {
        method: 'POST',
        headers: { 'content-type': 'application/json' },
        body: JSON.stringify({ scene: { clips: [c.id] }, clipTokens: { [c.id]: c.token } }),
      });
      assert.equal(made.status, 201);
      const { id, token } = await made.json();
      const ok = await fetch(`${s.url}/api/shares/${id}`, {
        method: 'DELETE',
        headers: { authorization: `Bearer ${token}` },
      });
      assert.equal(ok.status, 200);
    } finally {
      await s.close();
    }
  } finally {
    rmrf(dataDir);
  }
});

// A full disk (issue 16): the blob store is built with a promises-fs whose writes fail with
// ENOSPC or EDQUOT once `full` is set (the product writes every byte through that fs). Writes
// answer 507 { error, detail }, nothing half-written remains, reads and deletes keep working.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import fsp from 'node:fs/promises';
import path from 'node:path';
import { startApp, upload, rmrf, getJson, tinyBvh, cmuTakes } from './helpers.js';

const disk = { full: null, writtenWhileFull: 0 }; // full: null | 'ENOSPC' | 'EDQUOT'
const noSpace = (code) =>
  Object.assign(new Error(`${code}: no space left on device, write`), { code, errno: -28, syscall: 'write' });

// Writes succeed for a first few bytes once full, so a failure can land mid-upload.
const faultyFs = {
  ...fsp,
  async open(...args) {
    const fh = await fsp.open(...args);
    return new Proxy(fh, {
      get(target, prop) {
        if (prop === 'write') {
          return async (buf, ...rest) => {
            if (disk.full && (disk.writtenWhileFull += buf.length) > 64 * 1024) throw noSpace(disk.full);
            return target.write(buf, ...rest);
          };
        }
        if (prop === 'sync')
          return async () => {
            if (disk.full) throw noSpace(disk.full);
            return target.sync();
          };
        const v = Reflect.get(target, prop);
        return typeof v === 'function' ? v.bind(target) : v;
      },
    });
  },
};

let s;
let kept; // a clip stored before the disk filled
let share;
const takes = cmuTakes();
before(async () => {
  s = await startApp({ blobFs: faultyFs });
  const { body } = await upload(s.url, [
    { name: 'kept.bvh', bytes: tinyBvh(4) },
    { name: 'gone.bvh', bytes: tinyBvh(5) },
  ]);
  kept = body.clips;
  const res = await fetch(`${s.url}/api/shares`, {
    method: 'POST',
    headers: { 'content-type': 'application/json' },
    body: JSON.stringify({ scene: { clips: [kept[0].id] }, clipTokens: { [kept[0].id]: kept[0].token } }),
  });
  share = await res.json();
});
after(async () => {
  await s.close();
  rmrf(s.dataDir);
});

const folder = (name) => fs.readdirSync(path.join(s.dataDir, name)).sort();
const fill = (code) => {
  disk.full = code;
  disk.writtenWhileFull = 0;
};

for (const code of ['ENOSPC', 'EDQUOT']) {
  test(`${code}: an upload (small, or large and failing mid-body) answers 507; nothing is left`, async () => {
    const clipsBefore = folder('clips');
    const rows = s.app.store.q.allClipShas().size;
    fill(code);
    try {
      for (const bytes of [tinyBvh(3), takes[0].bytes]) {
        // 1 write; then hundreds of chunks
        const { res, body } = await upload(s.url, [{ name: 'new.bvh', bytes }]);
        assert.equal(res.status, 507, JSON.stringify(body));
        assert.deepEqual(body, { error: 'insufficient_storage', detail: body.detail });
        assert.match(body.detail, /no room/);
      }
    } finally {
      disk.full = null;
    }
    assert.deepEqual(folder('clips'), clipsBefore, 'no temp file, no new bytes');
    assert.equal(s.app.store.q.allClipShas().size, rows, 'no new row');
  });

  test(`${code}: a share with a result answers 507; no result file, no row`, async () => {
    const sharesBefore = folder('shares');
    const data = Buffer.alloc(200_000).toString('base64');
    fill(code);
    let res;
    try {
      res = await fetch(`${s.url}/api/shares`, {
        method: 'POST',
        headers: { 'content-type': 'application/json' },
        body: JSON.stringify({
          scene: { clips: [kept[0].id] },
          clipTokens: { [kept[0].id]: kept[0].token },
          result: { encoding: 'f32-base64', data },
        }),
      });
    } finally {
      disk.full = null;
    }
    assert.equal(res.status, 507);
    assert.equal((await res.json()).error, 'insufficient_storage');
    assert.deepEqual(folder('shares'), sharesBefore);
  });
}

test('while the disk is full, reads and deletes still work; afterwards writes work again', async () => {
  fill('ENOSPC');
  try {
    assert.equal((await getJson(`${s.url}/api/clips/${kept[0].id}`)).res.status, 200);
    const file = await fetch(`${s.url}/api/clips/${kept[0].id}/file`);
    assert.ok(Buffer.from(await file.arrayBuffer()).equals(tinyBvh(4)));
    assert.equal((await getJson(`${s.url}/api/shares/${share.id}`)).res.status, 200);
    const bearer = (t) => ({ method: 'DELETE', headers: { authorization: `Bearer ${t}` } });
    const del = await fetch(`${s.url}/api/clips/${kept[1].id}`, bearer(kept[1].token));
    assert.equal(del.status, 200);
    const delShare = await fetch(`${s.url}/api/shares/${share.id}`, bearer(share.token));
    assert.equal(delShare.status, 200);
  } finally {
    disk.full = null;
  }
  const again = await upload(s.url, [{ name: 'later.bvh', bytes: tinyBvh(6) }]);
  assert.equal(again.res.status, 201);
});

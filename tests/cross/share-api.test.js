// The share module against the real server: a share round trip keeps the scene, settings,
// edits and the Float32 result exactly; clips are uploaded once; unknown ids are clear errors;
// the share presents the clips' owner tokens and keeps its own, which deletes it; a share whose
// clip its owner deleted says so.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { buildApp } from '../../server/app.js';
import {
  createShare,
  loadShare,
  shareIdFromPath,
  uploadClips,
  uploadGroups,
  serverLimits,
  clipToken,
  shareToken,
  deleteShare,
} from '../../core/share/share-api.js';
import { cmuTakes } from '../data-dir.js';

test('share round trip through the server', async () => {
  const dataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-share-'));
  const app = await buildApp({ dataDir, logger: false });
  await app.listen({ port: 0, host: '127.0.0.1' });
  const base = `http://127.0.0.1:${app.server.address().port}`;
  try {
    const files = cmuTakes()[0].map((f) => ({ name: path.basename(f), bytes: new Uint8Array(fs.readFileSync(f)) }));
    const ids = await uploadClips(files, { base });
    assert.equal(ids.length, 2);
    assert.deepEqual(await uploadClips(files, { base }), ids, 'the same bytes map to the same clips');
    const positions = Float32Array.from({ length: 3 * 4 * 5 }, (_, i) => Math.sin(i) * 1.7);
    const share = await createShare(
      {
        files,
        scene: { names: ['A', 'B'] },
        settings: { method: 'mr', scale: [1.1, 0.9] },
        edits: [{ vertex: 3, frame: 10, target: [0.1, 1.2, 0.3] }],
        result: { positions, frames: 5, vertices: 4 },
      },
      { base },
    );
    assert.match(share.url, /^\/s\/[A-Za-z0-9_-]{22,}$/);
    assert.equal(shareIdFromPath(share.url), share.id);
    const back = await loadShare(share.id, { base });
    assert.deepEqual(back.settings, { method: 'mr', scale: [1.1, 0.9] });
    assert.deepEqual(back.edits, [{ vertex: 3, frame: 10, target: [0.1, 1.2, 0.3] }]);
    assert.deepEqual(back.scene.names, ['A', 'B']);
    assert.deepEqual(Array.from(back.result.positions), Array.from(positions));
    assert.equal(back.files.length, 2);
    back.files.forEach((f, i) =>
      assert.ok(Buffer.from(f.bytes).equals(Buffer.from(files[i].bytes)), `${f.name} bytes`),
    );
    await assert.rejects(loadShare('A'.repeat(22), { base }), /share: /);

    // Tokens: the share was accepted because it presented the clips' tokens; its own is kept.
    assert.ok(
      ids.every((id) => /^[A-Za-z0-9_-]{40,}$/.test(clipToken(id))),
      'the clip tokens are kept',
    );
    assert.equal(shareToken(share.id), share.token);
    assert.deepEqual(await deleteShare(share.id, { base }), { id: share.id, deleted: true });
    assert.equal(shareToken(share.id), null, 'forgotten once deleted');
    await assert.rejects(loadShare(share.id, { base }), /share: .*No share/);

    // The clip owner deletes a clip a share names: the share says which clip is gone.
    const second = await createShare({ files, result: { positions, frames: 5, vertices: 4 } }, { base });
    const del = await fetch(`${base}/api/clips/${ids[1]}`, {
      method: 'DELETE',
      headers: { authorization: `Bearer ${clipToken(ids[1])}` },
    });
    assert.equal(del.status, 200);
    await assert.rejects(
      loadShare(second.id, { base }),
      new RegExp(`clip removed by its owner \\(${files[1].name}\\)`),
    );
    // Sharing the same files again uploads the deleted one anew instead of naming it.
    const third = await createShare({ files }, { base });
    const back3 = await loadShare(third.id, { base });
    assert.notEqual(back3.scene.clips[1], ids[1], 'a new clip for the deleted one');
    assert.equal(back3.scene.clips[0], ids[0], 'the clip still stored is named again');
  } finally {
    await app.close();
  }
});

/** A valid BVH of `frames` frames (about 20 bytes each). */
function bvhOf(frames, seed) {
  const head = 'HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n';
  const lines = Array.from({ length: frames }, (_, f) => `${seed} ${f % 97} ${(f * 7) % 89}`);
  const motion = `MOTION\nFrames: ${frames}\nFrame Time: 0.01\n${lines.join('\n')}\n`;
  const text = `${head}End Site\n{\nOFFSET 0 1 0\n}\n}\n${motion}`;
  return new TextEncoder().encode(text);
}

test('clips go in as few requests as MAX_UPLOAD_MB allows; one file over it is refused naming it', async () => {
  const dataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-share-groups-'));
  const app = await buildApp({ dataDir, logger: false, maxUploadMb: 1 });
  await app.listen({ port: 0, host: '127.0.0.1' });
  const base = `http://127.0.0.1:${app.server.address().port}`;
  const posts = [];
  const fetch0 = globalThis.fetch;
  globalThis.fetch = (url, init) => {
    if (String(url).endsWith('/api/clips') && init?.method === 'POST') posts.push(url);
    return fetch0(url, init);
  };
  try {
    assert.deepEqual(await serverLimits(base), { maxUploadMb: 1, maxFrames: 500000 });
    // three files of about 0.45 MB: together over 1 MB, two fit one request
    const files = [1, 2, 3].map((k) => ({ name: `t${k}.bvh`, bytes: bvhOf(58000, k) }));
    assert.ok(files.every((f) => f.bytes.length > 0.4e6 && f.bytes.length < 0.5e6));
    const ids = await uploadClips(files, { base });
    assert.equal(posts.length, 2, 'two requests of at most 1 MB');
    assert.equal(new Set(ids).size, 3);
    for (const [i, id] of ids.entries()) {
      const back = new Uint8Array(await (await fetch0(`${base}/api/clips/${id}/file`)).arrayBuffer());
      assert.ok(Buffer.from(back).equals(Buffer.from(files[i].bytes)), `${files[i].name} stored as sent`);
    }
    const big = { name: 'big.bvh', bytes: bvhOf(170000, 4) };
    posts.length = 0;
    await assert.rejects(
      uploadClips([big], { base }),
      /upload: big\.bvh is 1\.\d MB, more than the limit of 1 MB \(the server's MAX_UPLOAD_MB setting\)/,
    );
    assert.equal(posts.length, 0, 'not sent');
    assert.deepEqual(
      uploadGroups(files, 1024 * 1024).map((g) => g.map((f) => f.name)),
      [['t1.bvh', 't2.bvh'], ['t3.bvh']],
    );
  } finally {
    globalThis.fetch = fetch0;
    await app.close();
  }
});

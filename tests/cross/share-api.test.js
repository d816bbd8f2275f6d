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

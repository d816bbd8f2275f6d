// Share ownership (issue 16): a share may only name clips whose owner token the request
// presents; a share has its own owner token and is deleted with it; deleting a clip that
// shares name is the owner's choice: the clip goes and those shares report it as removed.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startApp, upload, rmrf, getJson, tinyBvh } from './helpers.js';
import { hasBlob } from './stored.js';

let s;
before(async () => {
  s = await startApp();
});
after(async () => {
  await s.close();
  rmrf(s.dataDir);
});

const postShare = async (body) => {
  const res = await fetch(`${s.url}/api/shares`, {
    method: 'POST',
    headers: { 'content-type': 'application/json' },
    body: JSON.stringify(body),
  });
  return { res, body: await res.json() };
};
const del = async (what, id, token) => {
  const res = await fetch(`${s.url}/api/${what}/${id}`, {
    method: 'DELETE',
    headers: token ? { authorization: `Bearer ${token}` } : {},
  });
  return { res, body: await res.json() };
};
async function myClip(frames = 3) {
  const { res, body } = await upload(s.url, [{ name: `mine-${frames}.bvh`, bytes: tinyBvh(frames) }]);
  assert.equal(res.status, 201, JSON.stringify(body));
  return body.clips[0];
}
const result = {
  encoding: 'f32-base64',
  frames: 1,
  data: Buffer.from(new Float32Array([1, 2, 3]).buffer).toString('base64'),
};

test("a stranger's share naming my clip is refused (403); my own share with my token is made", async () => {
  const mine = await myClip(3);
  const theirs = await myClip(4); // the stranger's own clip, with its token
  const cases = [
    [undefined, [mine.id, theirs.id]],
    [{}, [mine.id, theirs.id]],
    [{ [theirs.id]: theirs.token }, [mine.id]],
    [{ [mine.id]: theirs.token, [theirs.id]: theirs.token }, [mine.id]], // a token of another clip
    [{ [mine.id]: 'x'.repeat(43), [theirs.id]: theirs.token }, [mine.id]],
  ];
  for (const [clipTokens, refused] of cases) {
    const { res, body } = await postShare({ scene: { clips: [mine.id, theirs.id] }, clipTokens });
    assert.equal(res.status, 403, JSON.stringify(clipTokens));
    assert.equal(body.error, 'forbidden');
    assert.equal(typeof body.detail, 'string');
    for (const id of [mine.id, theirs.id]) {
      assert.equal(body.detail.includes(id), refused.includes(id), `${body.detail} names ${refused}`);
    }
  }
  // The refused shares pinned nothing: the owner deletes the clip at once.
  const gone = await del('clips', mine.id, mine.token);
  assert.equal(gone.res.status, 200, JSON.stringify(gone.body));
  assert.equal(gone.body.deleted, true);

  const { res, body } = await postShare({ scene: { clips: [theirs.id] }, clipTokens: { [theirs.id]: theirs.token } });
  assert.equal(res.status, 201, JSON.stringify(body));
  assert.match(body.token, /^[A-Za-z0-9_-]{40,}$/, 'the share owner token, shown once');
  const back = await getJson(`${s.url}/api/shares/${body.id}`);
  assert.equal(back.body.token, undefined, 'the token is never shown again');
  assert.equal(back.body.clipTokens, undefined, 'clip tokens are not stored in the share');
  assert.doesNotMatch(
    (await s.app.store.q.getShare(body.id)).doc,
    new RegExp(theirs.token),
    'nor written to the database',
  );
  assert.notEqual((await s.app.store.q.getShare(body.id)).token_hash, body.token, 'stored hashed');
});

test('a share is deleted with its token, and not without it', async () => {
  const c = await myClip(5);
  const { res, body: share } = await postShare({ scene: { clips: [c.id] }, clipTokens: { [c.id]: c.token }, result });
  assert.equal(res.status, 201, JSON.stringify(share));
  const f32 = () => hasBlob(s.dataDir, 'shares', `${share.id}.f32`);
  assert.ok(await f32());
  const raw = await fetch(`${s.url}/api/shares/${share.id}/result`);
  assert.equal(raw.headers.get('cache-control'), 'no-cache', 'a deletable result is not cached as immutable');
  await raw.arrayBuffer();

  const none = await del('shares', share.id, null);
  assert.equal(none.res.status, 401);
  assert.equal(none.body.error, 'token_required');
  const wrong = await del('shares', share.id, c.token); // a clip token is not the share's
  assert.equal(wrong.res.status, 403);
  assert.equal(wrong.body.error, 'forbidden');
  assert.equal((await fetch(`${s.url}/api/shares/${share.id}`)).status, 200, 'still there');

  const ok = await del('shares', share.id, share.token);
  assert.equal(ok.res.status, 200, JSON.stringify(ok.body));
  assert.deepEqual(ok.body, { id: share.id, deleted: true });
  const after = await getJson(`${s.url}/api/shares/${share.id}`);
  assert.equal(after.res.status, 404);
  assert.equal(after.body.error, 'not_found');
  assert.equal(await f32(), false, 'the result file is removed');
  assert.equal((await fetch(`${s.url}/api/shares/${share.id}/result`)).status, 404);
  assert.equal((await del('shares', share.id, share.token)).res.status, 404);
  // The clip stays, and is no longer named by any share.
  assert.equal((await fetch(`${s.url}/api/clips/${c.id}`)).status, 200);
  assert.deepEqual(await s.app.store.q.sharesUsingClip(c.id), []);
});

test('deleting a clip that shares name: the clip goes, the shares say which clips were removed', async () => {
  const a = await myClip(6);
  const b = await myClip(7);
  const tokens = { [a.id]: a.token, [b.id]: b.token };
  const { body: share } = await postShare({
    scene: { clips: [a.id, b.id], files: ['a.bvh', 'b.bvh'] },
    clipTokens: tokens,
    result,
  });
  assert.ok(share.id, JSON.stringify(share));
  const before = await getJson(`${s.url}/api/shares/${share.id}`);
  assert.deepEqual(before.body.removedClips, []);

  const gone = await del('clips', a.id, a.token);
  assert.equal(gone.res.status, 200, JSON.stringify(gone.body));
  assert.equal(gone.body.deleted, true);
  assert.equal(gone.body.shares, 1, 'the answer says how many shares named it');
  assert.equal((await fetch(`${s.url}/api/clips/${a.id}/file`)).status, 404);

  const back = await getJson(`${s.url}/api/shares/${share.id}`);
  assert.equal(back.res.status, 200);
  assert.deepEqual(back.body.removedClips, [a.id]);
  assert.deepEqual(back.body.scene.clips, [a.id, b.id], 'the share itself is unchanged');
  assert.equal(back.body.result.frames, 1, 'the result is still there');
  assert.equal((await fetch(`${s.url}/api/clips/${b.id}/file`)).status, 200);
  // The share can still be deleted by its owner afterwards.
  assert.equal((await del('shares', share.id, share.token)).res.status, 200);
});

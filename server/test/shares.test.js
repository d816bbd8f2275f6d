// Shares: a round trip keeps every field and the exact Float32 result; ids are unguessable;
// shares name clips (no copies) and refuse unknown clips (ownership: share-owner.test.js).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startApp, upload, cmuTakes, rmrf, getJson } from './helpers.js';
import { blobNames, readBlob } from './stored.js';

const takes = cmuTakes();
let s;
let clips;

// Every share here presents the owner tokens of the clips uploaded in before().
const postShare = async (body) => {
  const clipTokens = Object.fromEntries(clips.map((c) => [c.id, c.token]));
  const res = await fetch(`${s.url}/api/shares`, {
    method: 'POST',
    headers: { 'content-type': 'application/json' },
    body: JSON.stringify({ clipTokens, ...body }),
  });
  return { res, body: await res.json() };
};

function sampleResult(frames = 12, vertices = 62) {
  const f = new Float32Array(frames * vertices * 3);
  for (let i = 0; i < f.length; i++) f[i] = Math.sin(i * 0.37) * 100 + i * 1e-3;
  f[0] = -0;
  f[1] = Number.MIN_VALUE;
  f[2] = 3.4e38; // edge values survive as bits
  return { floats: f, data: Buffer.from(f.buffer).toString('base64') };
}

before(async () => {
  s = await startApp();
  const { res, body } = await upload(
    s.url,
    takes.slice(0, 2).map((t) => ({ name: t.name, bytes: t.bytes })),
  );
  assert.equal(res.status, 201);
  clips = body.clips;
});
after(async () => {
  await s.close();
  rmrf(s.dataDir);
});

test('a share round trip returns the same JSON and the exact Float32 result', async () => {
  const { floats, data } = sampleResult();
  const share = {
    scene: { clips: clips.map((c) => c.id), names: ['A', 'B'], nested: { a: [1, 2, { b: null }] } },
    settings: { scale: [1.2, 0.8], lambda: 0.5, keyframeStep: 10 },
    edits: [{ frame: 40, joint: 'LeftHand', target: [1, 2, 3] }],
    result: { encoding: 'f32-base64', frames: 12, vertices: 62, data, extra: 'kept' },
  };
  const { res, body } = await postShare(share);
  assert.equal(res.status, 201, JSON.stringify(body));
  assert.match(body.id, /^[A-Za-z0-9_-]{22,}$/, 'base64url, >= 128 bits');
  assert.equal(body.url, `/s/${body.id}`);

  const back = await getJson(`${s.url}/api/shares/${body.id}`);
  assert.equal(back.res.status, 200);
  assert.equal(back.body.id, body.id);
  assert.equal(back.body.url, body.url);
  assert.deepEqual(back.body.scene, share.scene);
  assert.deepEqual(back.body.settings, share.settings);
  assert.deepEqual(back.body.edits, share.edits);
  assert.deepEqual(back.body.result, share.result);
  const got = new Float32Array(new Uint8Array(Buffer.from(back.body.result.data, 'base64')).buffer);
  assert.deepEqual(Buffer.from(got.buffer), Buffer.from(floats.buffer));

  // Kept as binary, not as JSON numbers.
  assert.equal((await readBlob(s.dataDir, 'shares', `${body.id}.f32`)).length, floats.byteLength);
  const row = await s.app.store.q.getShare(body.id);
  assert.ok(row.doc.length < 2000, 'the stored JSON does not hold the result numbers');

  const raw = await fetch(`${s.url}/api/shares/${body.id}/result`);
  assert.equal(raw.status, 200);
  assert.equal(raw.headers.get('content-type'), 'application/octet-stream');
  assert.deepEqual(Buffer.from(await raw.arrayBuffer()), Buffer.from(floats.buffer));
});

test('share ids are distinct and random', async () => {
  const ids = new Set();
  for (let i = 0; i < 5; i++) {
    const { res, body } = await postShare({ scene: { clips: [clips[0].id] }, settings: {}, edits: [] });
    assert.equal(res.status, 201);
    ids.add(body.id);
  }
  assert.equal(ids.size, 5);
  const one = [...ids][0];
  const back = await getJson(`${s.url}/api/shares/${one}`);
  assert.equal(back.body.result, null, 'a share without a result answers result: null');
  assert.equal((await fetch(`${s.url}/api/shares/${one}/result`)).status, 404);
});

test('a share names clips; it does not copy them', async () => {
  const before = await blobNames(s.dataDir, 'clips');
  const { res } = await postShare({
    scene: { clips: [clips[0].id, clips[1].id] },
    result: { encoding: 'f32-base64', data: sampleResult(2, 2).data },
  });
  assert.equal(res.status, 201);
  assert.deepEqual(await blobNames(s.dataDir, 'clips'), before);
});

test('unknown clips -> 404 naming them; unknown share -> 404', async () => {
  const { res, body } = await postShare({ scene: { clips: [clips[0].id, 'ZZZZZZZZZZZZZZZZZZZZZZ'] } });
  assert.equal(res.status, 404);
  assert.equal(body.error, 'clip_not_found');
  assert.match(body.detail, /ZZZZZZZZZZZZZZZZZZZZZZ/);
  assert.doesNotMatch(body.detail, new RegExp(clips[0].id));
  const none = await getJson(`${s.url}/api/shares/AAAAAAAAAAAAAAAAAAAAAA`);
  assert.equal(none.res.status, 404);
  assert.equal(none.body.error, 'not_found');
});

test('malformed shares are refused with 400 and a clear error word', async () => {
  const cases = [
    [{}, 'invalid_share'],
    [{ scene: { clips: [] } }, 'invalid_share'],
    [{ scene: { clips: [42] } }, 'invalid_share'],
    [{ scene: { clips: [clips[0].id] }, edits: {} }, 'invalid_share'],
    [{ scene: { clips: [clips[0].id] }, result: { encoding: 'json', data: [1, 2] } }, 'unsupported_encoding'],
    [{ scene: { clips: [clips[0].id] }, result: { encoding: 'f32-base64', data: 'not base64!' } }, 'invalid_share'],
    [
      { scene: { clips: [clips[0].id] }, result: { encoding: 'f32-base64', data: Buffer.alloc(3).toString('base64') } },
      'invalid_share',
    ], // not whole floats
    [
      {
        scene: { clips: [clips[0].id] },
        result: { encoding: 'f32-base64', frames: 3, data: Buffer.alloc(16).toString('base64') },
      },
      'invalid_share',
    ],
  ];
  for (const [share, error] of cases) {
    const { res, body } = await postShare(share);
    assert.equal(res.status, 400, JSON.stringify(share));
    assert.equal(body.error, error, JSON.stringify(share));
    assert.equal(typeof body.detail, 'string');
  }
  const bad = await fetch(`${s.url}/api/shares`, {
    method: 'POST',
    headers: { 'content-type': 'application/json' },
    body: '{"scene":',
  });
  assert.equal(bad.status, 400);
  const badBody = await bad.json();
  assert.equal(typeof badBody.error, 'string');
  assert.equal(badBody.stack, undefined);
});

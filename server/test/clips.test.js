// Clips: every CMU take uploads and comes back byte-identical; metadata; multi-file uploads;
// 20 parallel uploads; delete only with the owner token; shared content is kept until unused.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { createHash } from 'node:crypto';
import { startApp, upload, cmuTakes, getJson, rmrf, tinyBvh, repoRoot } from './helpers.js';
import { readBlob, blobNames, hasBlob } from './stored.js';

const sha = (b) => createHash('sha256').update(b).digest('hex');
let s;
const takes = cmuTakes();

before(async () => {
  // The parallel-upload test sends 20 at once from one address, past the default per-client cap.
  s = await startApp({ maxUploadsPerClient: 20 });
});
after(async () => {
  await s.close();
  rmrf(s.dataDir);
});

async function fileBytes(id) {
  const res = await fetch(`${s.url}/api/clips/${id}/file`);
  assert.equal(res.status, 200);
  return { res, bytes: Buffer.from(await res.arrayBuffer()) };
}

test(`each of the ${takes.length} CMU takes uploads, validates and comes back byte-identical`, async () => {
  assert.ok(takes.length >= 2, 'expected the CMU takes');
  for (const take of takes) {
    const { res, body } = await upload(s.url, [{ name: take.name, bytes: take.bytes }]);
    assert.equal(res.status, 201, `${take.name}: ${JSON.stringify(body)}`);
    assert.equal(body.clips.length, 1);
    const c = body.clips[0];
    assert.match(c.id, /^[A-Za-z0-9_-]{22,}$/);
    assert.match(c.token, /^[A-Za-z0-9_-]{40,}$/);
    assert.equal(c.name, take.name);
    assert.equal(c.format, 'bvh');
    assert.equal(c.characters.length, 1);
    assert.equal(typeof c.characters[0], 'string');
    // The header says Frames: N and the first line is the T-pose the reader leaves out.
    const declared = Number(/Frames:\s*(\d+)/.exec(take.bytes.toString('latin1'))[1]);
    assert.ok(c.frames === declared || c.frames === declared - 1, `${take.name}: frames ${c.frames} vs ${declared}`);
    assert.ok(Math.abs(c.fps - 120) < 0.1, `${take.name}: fps ${c.fps}`);

    const { res: fr, bytes } = await fileBytes(c.id);
    assert.ok(bytes.equals(take.bytes), `${take.name}: bytes differ`);
    assert.match(fr.headers.get('content-type'), /^text\/plain/);
    assert.equal(fr.headers.get('cross-origin-resource-policy'), 'same-origin');
    assert.match(fr.headers.get('content-disposition'), new RegExp(take.name.replace('.', '\\.')));

    const etag = fr.headers.get('etag');
    assert.equal(etag, `"${sha(take.bytes)}"`);
    const again = await fetch(`${s.url}/api/clips/${c.id}/file`, { headers: { 'if-none-match': etag } });
    assert.equal(again.status, 304);

    const meta = await getJson(`${s.url}/api/clips/${c.id}`);
    assert.equal(meta.res.status, 200);
    assert.equal(meta.body.sha256, sha(take.bytes));
    assert.equal(meta.body.size, take.bytes.length);
    assert.equal(meta.body.joints, 31);
    assert.equal(meta.body.token, undefined, 'metadata must not reveal the token');
    assert.equal(meta.body.token_hash, undefined, 'metadata must not reveal the token hash');
    // Content-addressed storage.
    const stored = await readBlob(s.dataDir, 'clips', sha(take.bytes));
    assert.ok(stored.equals(take.bytes));
  }
});

test('one request with several files (any field names) answers one entry per file', async () => {
  const files = takes.slice(0, 3).map((t, i) => ({ name: t.name, bytes: t.bytes, field: ['a', 'clip', 'x[]'][i] }));
  const { res, body } = await upload(s.url, files);
  assert.equal(res.status, 201, JSON.stringify(body));
  assert.deepEqual(
    body.clips.map((c) => c.name),
    files.map((f) => f.name),
  );
  assert.equal(new Set(body.clips.map((c) => c.id)).size, 3);
  for (const [i, c] of body.clips.entries()) {
    assert.ok((await fileBytes(c.id)).bytes.equals(files[i].bytes));
  }
});

test('20 parallel uploads all succeed with their own bytes', async () => {
  const jobs = Array.from({ length: 20 }, (_, i) => {
    const take = takes[i % takes.length];
    // Half of them unique content (tiny BVHs with different frame counts), half shared content.
    const bytes = i % 2 ? take.bytes : tinyBvh(2 + i);
    return { name: i % 2 ? take.name : `tiny-${i}.bvh`, bytes };
  });
  const results = await Promise.all(jobs.map((j) => upload(s.url, [j])));
  for (const [i, r] of results.entries()) assert.equal(r.res.status, 201, `upload ${i}: ${JSON.stringify(r.body)}`);
  const ids = results.map((r) => r.body.clips[0].id);
  assert.equal(new Set(ids).size, 20, 'ids must be distinct');
  const back = await Promise.all(ids.map((id) => fileBytes(id)));
  for (const [i, b] of back.entries()) assert.ok(b.bytes.equals(jobs[i].bytes), `upload ${i}: bytes differ`);
  const tmp = (await blobNames(s.dataDir, 'clips')).filter((n) => n.startsWith('.tmp-'));
  assert.deepEqual(tmp, [], 'no temp files left');
});

test('delete needs the owner token; shared bytes stay until the last clip naming them goes', async () => {
  const take = takes[0];
  const a = (await upload(s.url, [{ name: 'a.bvh', bytes: take.bytes }])).body.clips[0];
  const b = (await upload(s.url, [{ name: 'b.bvh', bytes: take.bytes }])).body.clips[0];
  const stored = () => hasBlob(s.dataDir, 'clips', sha(take.bytes));

  let res = await fetch(`${s.url}/api/clips/${a.id}`, { method: 'DELETE' });
  assert.equal(res.status, 401);
  assert.equal((await res.json()).error, 'token_required');
  res = await fetch(`${s.url}/api/clips/${a.id}`, {
    method: 'DELETE',
    headers: { authorization: `Bearer ${b.token}` },
  });
  assert.equal(res.status, 403, "another clip's token must not work");
  assert.equal((await res.json()).error, 'forbidden');
  assert.equal((await getJson(`${s.url}/api/clips/${a.id}`)).res.status, 200, 'still there');

  res = await fetch(`${s.url}/api/clips/${a.id}`, {
    method: 'DELETE',
    headers: { authorization: `Bearer ${a.token}` },
  });
  assert.equal(res.status, 200);
  assert.deepEqual(await res.json(), { id: a.id, deleted: true, shares: 0 });
  assert.equal((await getJson(`${s.url}/api/clips/${a.id}`)).res.status, 404);
  assert.equal((await fetch(`${s.url}/api/clips/${a.id}/file`)).status, 404);
  assert.ok(await stored(), 'b still names the same bytes');
  assert.ok((await fileBytes(b.id)).bytes.equals(take.bytes));

  res = await fetch(`${s.url}/api/clips/${b.id}`, { method: 'DELETE', headers: { 'x-clip-token': b.token } });
  assert.equal(res.status, 200);
  // Other uploads of this take from earlier tests still exist, so count rows by sha instead.
  const rows = await s.app.store.q.shaInUse(sha(take.bytes));
  assert.equal(await stored(), rows, 'file kept exactly when some clip still names it');

  const gone = await fetch(`${s.url}/api/clips/${b.id}`, { method: 'DELETE', headers: { 'x-clip-token': b.token } });
  assert.equal(gone.status, 404);
});

test('the last clip with some content takes its file with it', async () => {
  const bytes = tinyBvh(77);
  const c = (await upload(s.url, [{ name: 'only.bvh', bytes }])).body.clips[0];
  const stored = () => hasBlob(s.dataDir, 'clips', sha(bytes));
  assert.ok(await stored());
  const res = await fetch(`${s.url}/api/clips/${c.id}`, {
    method: 'DELETE',
    headers: { authorization: `Bearer ${c.token}` },
  });
  assert.equal(res.status, 200);
  assert.equal(await stored(), false);
});

test('unknown clip ids answer 404 JSON', async () => {
  for (const p of [
    '/api/clips/AAAAAAAAAAAAAAAAAAAAAA',
    '/api/clips/AAAAAAAAAAAAAAAAAAAAAA/file',
    '/api/clips/..%2f..%2fetc',
  ]) {
    const { res, body } = await getJson(`${s.url}${p}`);
    assert.equal(res.status, 404, p);
    assert.equal(body.error, 'not_found');
    assert.match(body.detail, /clip/);
  }
});

const fbxDir = path.join(repoRoot, 'tests', 'fixtures', 'fbx');
const fbxFixtures = ['demo-duet.fbx', 'two-bone-ascii.fbx'].map((n) => path.join(fbxDir, n));
test(
  'FBX fixtures (binary with two characters, ASCII) upload and come back byte-identical; a skeleton-less FBX is 400',
  { skip: !fbxFixtures.every((f) => fs.existsSync(f)) && `FBX fixtures missing in ${fbxDir}` },
  async () => {
    const files = fbxFixtures.map((f) => ({ name: path.basename(f), bytes: fs.readFileSync(f) }));
    const { res, body } = await upload(s.url, files);
    assert.equal(res.status, 201, JSON.stringify(body));
    assert.deepEqual(
      body.clips.map((c) => c.format),
      ['fbx', 'fbx'],
    );
    assert.equal(body.clips[0].characters.length, 2, 'demo-duet.fbx holds two characters');
    for (const [i, c] of body.clips.entries()) {
      const { res: fr, bytes } = await fileBytes(c.id);
      assert.ok(bytes.equals(files[i].bytes), `${c.name}: bytes differ`);
      assert.equal(fr.headers.get('content-type'), 'application/octet-stream');
    }
    const noSkel = path.join(fbxDir, 'no-skeleton.fbx');
    if (fs.existsSync(noSkel)) {
      const bad = await upload(s.url, [{ name: 'no-skeleton.fbx', bytes: fs.readFileSync(noSkel) }]);
      assert.equal(bad.res.status, 400);
      assert.equal(bad.body.error, 'malformed_file');
      assert.match(bad.body.detail, /no-skeleton\.fbx/);
    }
  },
);

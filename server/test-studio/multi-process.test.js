// Two server processes on one PostgreSQL + S3 store: what one stores, the other lists, serves,
// shares and deletes; 200 parallel uploads spread over both read back byte-exact from the
// other; SIGKILL mid-upload (three times) leaves no row without its object, the sweep removes
// the orphans, and the surviving process serves throughout.
import { test, after, before } from 'node:test';
import assert from 'node:assert/strict';
import { createHash } from 'node:crypto';
import { upload, tinyBvh, cmuTakes } from '../test/helpers.js';
import { startServer, namespace, inspect } from './servers.js';

const sha = (b) => createHash('sha256').update(b).digest('hex');
const takes = cmuTakes();
const ns = namespace();
const look = inspect(ns);
const GRACE_MS = 1500; // long enough for the survivor's in-flight uploads, short for the test
let a;
let b;

before(async () => {
  a = await startServer({ ...ns, ORPHAN_GRACE_MS: String(GRACE_MS) });
  b = await startServer({ ...ns, ORPHAN_GRACE_MS: String(GRACE_MS) });
});
after(async () => {
  await Promise.all([a?.stop(), b?.stop()]);
  await look.close();
});

const bytesOf = async (url, id) => Buffer.from(await (await fetch(`${url}/api/clips/${id}/file`)).arrayBuffer());

test('a clip uploaded through one process is read, shared and deleted through the other', async () => {
  const { res, body } = await upload(a.url, [{ name: takes[0].name, bytes: takes[0].bytes }]);
  assert.equal(res.status, 201, JSON.stringify(body));
  const c = body.clips[0];
  const meta = await (await fetch(`${b.url}/api/clips/${c.id}`)).json();
  assert.equal(meta.sha256, sha(takes[0].bytes));
  assert.ok((await bytesOf(b.url, c.id)).equals(takes[0].bytes));
  const made = await fetch(`${b.url}/api/shares`, {
    method: 'POST',
    headers: { 'content-type': 'application/json' },
    body: JSON.stringify({
      scene: { clips: [c.id] },
      clipTokens: { [c.id]: c.token },
      result: {
        encoding: 'f32-base64',
        frames: 1,
        data: Buffer.from(new Float32Array([1, 2]).buffer).toString('base64'),
      },
    }),
  });
  assert.equal(made.status, 201);
  const share = await made.json();
  const back = await (await fetch(`${a.url}/api/shares/${share.id}`)).json();
  assert.deepEqual(back.scene.clips, [c.id]);
  assert.equal(Buffer.from(back.result.data, 'base64').length, 8);
  const del = await fetch(`${b.url}/api/clips/${c.id}`, {
    method: 'DELETE',
    headers: { authorization: `Bearer ${c.token}` },
  });
  assert.equal(del.status, 200);
  assert.equal((await fetch(`${a.url}/api/clips/${c.id}`)).status, 404);
  assert.deepEqual((await (await fetch(`${a.url}/api/shares/${share.id}`)).json()).removedClips, [c.id]);
  const gone = await fetch(`${a.url}/api/shares/${share.id}`, {
    method: 'DELETE',
    headers: { 'x-share-token': share.token },
  });
  assert.equal(gone.status, 200);
  assert.equal((await fetch(`${b.url}/api/shares/${share.id}/result`)).status, 404);
});

test('200 parallel uploads over both processes: every file read back byte-exact from the other', async () => {
  const files = Array.from({ length: 200 }, (_, i) =>
    i % 10 === 0
      ? { name: takes[i % takes.length].name, bytes: takes[i % takes.length].bytes } // shared content too
      : { name: `tiny-${i}.bvh`, bytes: tinyBvh(2 + i) },
  );
  const results = await Promise.all(files.map((f, i) => upload(i % 2 ? b.url : a.url, [f])));
  results.forEach((r, i) => assert.equal(r.res.status, 201, `upload ${i}: ${JSON.stringify(r.body)}`));
  const back = await Promise.all(results.map((r, i) => bytesOf(i % 2 ? a.url : b.url, r.body.clips[0].id)));
  back.forEach((bytes, i) => assert.ok(bytes.equals(files[i].bytes), `upload ${i} differs, read from the other`));
  const objects = new Set(await look.objects());
  for (const s of await look.rowShas()) assert.ok(objects.has(s), `row without object ${s}`);
  assert.equal([...objects].filter((n) => n.startsWith('.tmp-')).length, 0, 'no temp objects left');
});

test('SIGKILL mid-upload three times: no row without its object, orphans swept, the other serves', async (t) => {
  let survivorOk = 0;
  for (let round = 0; round < 3; round++) {
    const victim = round === 0 ? a : await startServer({ ...ns, ORPHAN_GRACE_MS: String(GRACE_MS) });
    // Uploads in flight on the victim (some get their bytes stored, some a row, some neither).
    const inFlight = Array.from({ length: 40 }, (_, i) =>
      upload(victim.url, [{ name: `k${round}-${i}.bvh`, bytes: tinyBvh(300 + round * 100 + i) }]).catch(() => null),
    );
    await new Promise((r) => setTimeout(r, 80 + round * 60));
    victim.child.kill('SIGKILL');
    await victim.exited;
    await Promise.all(inFlight);
    // The survivor serves meanwhile and afterwards.
    const { res, body } = await upload(b.url, [{ name: `s${round}.bvh`, bytes: tinyBvh(900 + round) }]);
    assert.equal(res.status, 201, JSON.stringify(body));
    assert.ok((await bytesOf(b.url, body.clips[0].id)).equals(tinyBvh(900 + round)));
    survivorOk++;
    const objects = new Set(await look.objects());
    for (const s of await look.rowShas()) assert.ok(objects.has(s), `round ${round}: a row without its object (${s})`);
  }
  assert.equal(survivorOk, 3);
  const rowsBefore = new Set(await look.rowShas());
  const orphans = (await look.objects()).filter((n) => !rowsBefore.has(n));
  t.diagnostic(`objects no row names after the kills: ${orphans.length}`);
  // An orphan as a crash between commit and insert leaves it, on top of whatever the kills left.
  await look.put('clips', 'f'.repeat(64), 'bytes whose row never got written');
  await look.put('clips', '.tmp-1-dead', 'half an upload');
  await new Promise((r) => setTimeout(r, GRACE_MS + 200));
  // A process started now sweeps at start: objects older than the grace that no row names go.
  a = await startServer({ ...ns, ORPHAN_GRACE_MS: String(GRACE_MS) });
  const rows = new Set(await look.rowShas());
  const objects = await look.objects();
  assert.deepEqual(
    objects.filter((n) => !rows.has(n)),
    [],
    'orphans left after the sweep',
  );
  for (const s of rows) assert.ok(objects.includes(s), `a row without its object (${s})`);
});

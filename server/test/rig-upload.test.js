// Rig uploads (issue #11: a share carries the performers' own characters): with the form field
// kind=rig, GLB/glTF/FBX/BVH characters are checked with core/rig/read-rig.js and stored like
// clips (byte-identical, owner token); a file with no skeleton is refused with the reader's
// message; without kind=rig a GLB is still not a clip, and a rig FBX without motion neither.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { startApp, rmrf, repoRoot } from './helpers.js';

const rig = (name) => ({ name, bytes: fs.readFileSync(path.join(repoRoot, 'tests/fixtures/rigs', name)) });
let s;
before(async () => {
  s = await startApp();
});
after(async () => {
  await s.close();
  rmrf(s.dataDir);
});

async function send(files, kind) {
  const form = new FormData();
  if (kind) form.append('kind', kind);
  files.forEach((f) => form.append('clips', new Blob([f.bytes]), f.name));
  const res = await fetch(`${s.url}/api/clips`, { method: 'POST', body: form });
  return { res, body: await res.json() };
}

test('kind=rig: GLB, FBX and BVH characters are stored and come back byte-identical', async () => {
  const files = [rig('mannequin.glb'), rig('mixamo.fbx'), rig('mixamo-apose.bvh')];
  const { res, body } = await send(files, 'rig');
  assert.equal(res.status, 201, JSON.stringify(body));
  assert.deepEqual(
    body.clips.map((c) => c.format),
    ['glb', 'fbx', 'bvh'],
  );
  assert.deepEqual(
    body.clips.map((c) => c.joints),
    [31, 25, 25],
  );
  assert.deepEqual(
    body.clips.map((c) => c.characters),
    [['mannequin'], ['mixamo'], ['mixamo-apose']],
  );
  for (const [i, c] of body.clips.entries()) {
    assert.match(c.token, /^[A-Za-z0-9_-]{40,}$/);
    const got = await fetch(`${s.url}/api/clips/${c.id}/file`);
    assert.equal(got.status, 200);
    assert.ok(Buffer.from(await got.arrayBuffer()).equals(files[i].bytes), `${files[i].name} byte-identical`);
    if (c.format === 'glb') assert.equal(got.headers.get('content-type'), 'model/gltf-binary');
  }
});

test("kind=rig: a file with no skeleton is refused with the reader's message", async () => {
  const { res, body } = await send([rig('no-skeleton.glb')], 'rig');
  assert.equal(res.status, 400);
  assert.match(body.detail, /no-skeleton\.glb has no skeleton/);
});

test('without kind=rig a GLB is not a clip, and a rig FBX without motion is refused as a clip', async () => {
  const glb = await send([rig('mannequin.glb')]);
  assert.equal(glb.res.status, 415);
  assert.match(glb.body.detail, /accepted: \.bvh, \.fbx/);
  const fbx = await send([rig('mixamo.fbx')]);
  assert.equal(fbx.res.status, 400);
  assert.match(fbx.body.detail, /no animation/);
});

// Names from uploads (issue 16): stored as given within 255 code units, truncation never splits
// a surrogate pair, and bidi controls are removed wherever a name is shown; clip answers follow
// their response schemas.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startApp, upload, rmrf, getJson, tinyBvh } from './helpers.js';
import { truncateName, shownName } from '../names.js';

const LONE_SURROGATE = /[\ud800-\udbff](?![\udc00-\udfff])|(?<![\ud800-\udbff])[\udc00-\udfff]/;
const BIDI = /[\u202a-\u202e\u2066-\u2069]/;
let s;
before(async () => {
  s = await startApp();
});
after(async () => {
  await s.close();
  rmrf(s.dataDir);
});

test('a long name of astral characters is cut at 255 code units between pairs, and served', async () => {
  // 404 code units: cutting to the last 255 starts inside a pair unless the cut is careful.
  const name = '\u{1F600}'.repeat(200) + '.bvh';
  const { res, body } = await upload(s.url, [{ name, bytes: tinyBvh() }]);
  assert.equal(res.status, 201, JSON.stringify(body));
  const c = body.clips[0];
  assert.ok(c.name.length <= 255 && c.name.length >= 254, `${c.name.length} code units`);
  assert.ok(c.name.endsWith('\u{1F600}.bvh'), 'the end (with the extension) is kept');
  assert.doesNotMatch(c.name, LONE_SURROGATE);
  assert.doesNotMatch((await s.app.store.q.getClip(c.id)).name, LONE_SURROGATE, 'stored well-formed');
  const meta = await getJson(`${s.url}/api/clips/${c.id}`);
  assert.equal(meta.body.name, c.name);
  const file = await fetch(`${s.url}/api/clips/${c.id}/file`);
  assert.equal(file.status, 200, 'the download names it in Content-Disposition');
  const utf8Name = /filename\*=UTF-8''(.*)$/.exec(file.headers.get('content-disposition'))[1];
  assert.ok(decodeURIComponent(utf8Name).endsWith('.bvh'));
});

test('bidi override characters are kept in the database but never shown', async () => {
  const name = 'report\u202Efdp.\u2066x\u2069.bvh';
  const { res, body } = await upload(s.url, [{ name, bytes: tinyBvh() }]);
  assert.equal(res.status, 201);
  const c = body.clips[0];
  assert.equal(c.name, 'reportfdp.x.bvh');
  assert.equal((await s.app.store.q.getClip(c.id)).name, name, 'stored as given');
  const meta = await getJson(`${s.url}/api/clips/${c.id}`);
  assert.doesNotMatch(meta.body.name, BIDI);
  meta.body.characters.forEach((ch) => assert.doesNotMatch(ch, BIDI));
  const file = await fetch(`${s.url}/api/clips/${c.id}/file`);
  assert.doesNotMatch(decodeURIComponent(file.headers.get('content-disposition').split("''")[1]), BIDI);
  // An unsupported file's error names it shown safely too.
  const bad = await upload(s.url, [{ name: 'x\u202E.txt', bytes: Buffer.from('hi') }]);
  assert.equal(bad.res.status, 415);
  assert.doesNotMatch(bad.body.detail, BIDI);
});

test('truncateName and shownName on their own', () => {
  assert.equal(truncateName('ab\u{1F600}', 3), 'ab', 'the pair is dropped whole from the end');
  assert.equal(truncateName('\u{1F600}ab', 3, { keepEnd: true }), 'ab', 'and from the start');
  assert.equal(truncateName('abcd', 3), 'abc');
  assert.equal(shownName('a\u202Ab\u202Bc\u202Cd\u202De\u202Ef\u2066g\u2067h\u2068i\u2069'), 'abcdefghi');
  assert.equal(shownName('a\ud800b'), 'a\ufffdb', 'a lone surrogate is shown as U+FFFD');
});

test('clip answers carry exactly the documented fields (response schemas), never the token hash', async () => {
  const { body } = await upload(s.url, [{ name: 'fields.bvh', bytes: tinyBvh() }]);
  const c = body.clips[0];
  assert.deepEqual(Object.keys(c).sort(), [
    'characters',
    'format',
    'fps',
    'frames',
    'id',
    'joints',
    'name',
    'sha256',
    'size',
    'token',
  ]);
  const meta = await getJson(`${s.url}/api/clips/${c.id}`);
  assert.deepEqual(Object.keys(meta.body).sort(), [
    'characters',
    'format',
    'fps',
    'frames',
    'id',
    'joints',
    'name',
    'sha256',
    'size',
    'uploadedAt',
  ]);
  assert.equal(JSON.stringify(meta.body).includes((await s.app.store.q.getClip(c.id)).token_hash), false);
});

test("a share's title, file names and character names come back without bidi controls", async () => {
  const { body } = await upload(s.url, [{ name: 'a.bvh', bytes: tinyBvh() }]);
  const c = body.clips[0];
  const scene = {
    clips: [c.id],
    title: 'duet\u202E4pm.exe',
    files: ['a\u2066.bvh'],
    characters: [{ name: 'Lead\u202D' }],
  };
  const res = await fetch(`${s.url}/api/shares`, {
    method: 'POST',
    headers: { 'content-type': 'application/json' },
    body: JSON.stringify({ scene, clipTokens: { [c.id]: c.token } }),
  });
  assert.equal(res.status, 201);
  const back = await getJson(`${s.url}/api/shares/${(await res.json()).id}`);
  assert.equal(back.body.scene.title, 'duet4pm.exe');
  assert.deepEqual(back.body.scene.files, ['a.bvh']);
  assert.equal(back.body.scene.characters[0].name, 'Lead');
});

// Share documents are checked by schema and by limits on depth, size and string lengths
// (issue 16): each breach is a 400/413 { error, detail } naming the reason, never a 500.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startApp, upload, rmrf, tinyBvh } from './helpers.js';
import { SHARE_LIMITS } from '../share-schema.js';

let s;
let clip;
before(async () => {
  s = await startApp();
  const { body } = await upload(s.url, [{ name: 'a.bvh', bytes: tinyBvh() }]);
  clip = body.clips[0];
});
after(async () => {
  await s.close();
  rmrf(s.dataDir);
});

const base = () => ({ scene: { clips: [clip.id] }, clipTokens: { [clip.id]: clip.token } });
async function post(json) {
  const res = await fetch(`${s.url}/api/shares`, {
    method: 'POST',
    headers: { 'content-type': 'application/json' },
    body: typeof json === 'string' ? json : JSON.stringify(json),
  });
  const body = await res.json();
  assert.deepEqual(
    Object.keys(body).sort(),
    res.ok ? Object.keys(body).sort() : ['detail', 'error'],
    JSON.stringify(body),
  );
  return { status: res.status, body };
}
const nested = (depth, open, close) => `${open.repeat(depth)}1${close.repeat(depth)}`;
const withRaw = (key, raw) => JSON.stringify(base()).replace(/}$/, `,"${key}":${raw}}`);

test('a deeply nested share (objects or arrays, 10 to 100 000 levels) is 400 too_deep, not 500', async () => {
  for (const depth of [SHARE_LIMITS.maxDepth + 1, 10_000, 100_000]) {
    for (const [key, raw] of [
      ['settings', nested(depth, '{"a":', '}')],
      ['edits', nested(depth, '[', ']')],
    ]) {
      const { status, body } = await post(withRaw(key, raw));
      assert.equal(status, 400, `${key} ${depth} deep: ${JSON.stringify(body)}`);
      assert.equal(body.error, 'too_deep');
      assert.match(body.detail, new RegExp(`deeper than ${SHARE_LIMITS.maxDepth} levels \\(at body\\.${key}`));
    }
  }
  // A document as deep as the limit allows is fine.
  const ok = await post(withRaw('settings', nested(SHARE_LIMITS.maxDepth - 2, '{"a":', '}')));
  assert.equal(ok.status, 201, JSON.stringify(ok.body));
});

test('long strings and keys are refused; result.data may be long', async () => {
  const long = 'x'.repeat(SHARE_LIMITS.maxStringLength + 1);
  let r = await post({ ...base(), settings: { note: long } });
  assert.equal(r.status, 400);
  assert.equal(r.body.error, 'string_too_long');
  assert.match(r.body.detail, /body\.settings\.note/);
  r = await post({ ...base(), edits: [{ [long]: 1 }] });
  assert.equal(r.body.error, 'string_too_long');
  r = await post({ ...base(), scene: { clips: [clip.id], title: 't'.repeat(SHARE_LIMITS.maxNameLength + 1) } });
  assert.equal(r.status, 400);
  assert.equal(r.body.error, 'invalid_share');
  assert.match(r.body.detail, /body\.scene\.title must NOT have more than 1024 characters/);
  const data = Buffer.alloc(300_000).toString('base64'); // 400 000 base64 characters
  r = await post({ ...base(), result: { encoding: 'f32-base64', frames: 1, data } });
  assert.equal(r.status, 201, JSON.stringify(r.body));
});

test('too many values, or too large a document, is 413 share_too_large', async () => {
  let r = await post(withRaw('edits', `[${'0,'.repeat(SHARE_LIMITS.maxValues)}0]`));
  assert.equal(r.status, 413);
  assert.equal(r.body.error, 'share_too_large');
  const chunk = 'y'.repeat(SHARE_LIMITS.maxStringLength - 10);
  const count = Math.ceil(SHARE_LIMITS.maxDocBytes / chunk.length) + 1;
  const settings = Object.fromEntries(Array.from({ length: count }, (_, i) => [`k${i}`, chunk]));
  r = await post({ ...base(), settings });
  assert.equal(r.status, 413);
  assert.equal(r.body.error, 'share_too_large');
  assert.match(r.body.detail, /bytes of JSON/);
});

test('the shape is checked by schema: types as sent, no unknown top-level fields', async () => {
  const cases = [
    [{ ...base(), scene: { clips: [clip.id, 42] } }, /body\.scene\.clips\.1 must be string/],
    [{ ...base(), result: { encoding: 'f32-base64', frames: '1', data: '' } }, /body\.result\.frames must be integer/],
    [{ ...base(), settings: [] }, /body\.settings must be object/],
    [{ ...base(), clipTokens: { [clip.id]: 5 } }, /must be string/],
    [{ ...base(), owner: 'me' }, /must NOT have additional properties \("owner"\)/],
    [
      { ...base(), scene: { clips: Array(SHARE_LIMITS.maxClips + 1).fill(clip.id) } },
      /must NOT have more than 64 items/,
    ],
    [[1, 2], /must be a JSON object/],
    ['"just a string"', /must be a JSON object/],
  ];
  for (const [share, detail] of cases) {
    const r = await post(share);
    assert.equal(r.status, 400, JSON.stringify(share).slice(0, 100));
    assert.equal(r.body.error, 'invalid_share');
    assert.match(r.body.detail, detail);
  }
});

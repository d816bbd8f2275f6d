// Props in a share (issue 18): a share's scene carries its props (core/share/share-props.js), the
// server keeps them as they were sent (their names shown safely), and they come back as the same
// props; a broken prop in a share is a clear error when it is opened.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startApp, upload, cmuTakes, rmrf, getJson } from './helpers.js';
import { sharedProps, propsFromShare } from '../../core/share/share-props.js';
import { makePropScene } from '../../core/demo/prop-scenes.js';

let s;
let clips;
before(async () => {
  s = await startApp();
  const { res, body } = await upload(
    s.url,
    cmuTakes()
      .slice(0, 2)
      .map((t) => ({ name: t.name, bytes: t.bytes })),
  );
  assert.equal(res.status, 201);
  clips = body.clips;
});
after(async () => {
  await s.close();
  rmrf(s.dataDir);
});

test('a share keeps its props: the box and its motion come back within a micrometre', async () => {
  const [box] = makePropScene('carry').props;
  box.name = 'box\u202e'; // a bidi control: shown safely
  const scene = { clips: clips.map((c) => c.id), props: sharedProps([{ ...box, scaleWith: 1 }]) };
  const res = await fetch(`${s.url}/api/shares`, {
    method: 'POST',
    headers: { 'content-type': 'application/json' },
    body: JSON.stringify({ scene, clipTokens: Object.fromEntries(clips.map((c) => [c.id, c.token])) }),
  });
  const made = await res.json();
  assert.equal(res.status, 201, JSON.stringify(made));
  const back = await getJson(`${s.url}/api/shares/${made.id}`);
  const [p] = propsFromShare(back.body.scene.props, 2);
  assert.equal(p.name, 'box');
  assert.equal(p.kind, 'moving');
  assert.equal(p.scaleWith, 1);
  assert.equal(p.frameCount, box.frameCount);
  assert.deepEqual(p.box, box.box);
  let worst = 0;
  for (let i = 0; i < p.pose.length; i++) worst = Math.max(worst, Math.abs(p.pose[i] - box.pose[i]));
  assert.ok(worst <= 5e-7, `pose differs by ${worst}`);
});

test('a broken prop in a share is named when it is opened', () => {
  const [stool] = makePropScene('sit').props;
  const good = sharedProps([stool]);
  assert.equal(propsFromShare(good, 1).length, 1);
  assert.throws(() => propsFromShare([{ ...good[0], kind: 'wobbly' }], 1), /prop 1 has kind 'wobbly'/);
  assert.throws(() => propsFromShare([{ ...good[0], pose: [1, 2] }], 1), /prop 1 has a broken motion/);
  assert.throws(() => propsFromShare([{ ...good[0], scaleWith: 3 }], 1), /scales with a character/);
  assert.throws(() => propsFromShare('x', 1), /not a list/);
});

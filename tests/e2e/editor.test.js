// End-to-end: the editor (issue 5). One page, the real server and Chromium: first the demo
// scene (on-the-fly solve, measures, layers, re-solve while playing, undo, keyboard, the solver and
// clean-foot-skate settings, a bad
// file), then a CMU two-subject take opened through "Open clips" (scale 1.1 / 0.9, metrics,
// dragging a hand with the gizmo, undo, BVH export read back with parseBVH, glTF export).
// Screenshots go to tests/artifacts/editor-*.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { closeEditor, downloadsOf, openEditor, waitSolved } from './helpers/editor.js';
import { saveArtifact } from './helpers/artifacts.js';
import { cmuTakes } from '../data-dir.js';
import { parseBVH } from '../../core/formats/bvh.js';
import { DEMO_SCALES } from '../../core/demo/demo-defaults.js';

let editor, probe, page, errors;
const canvas = () => page.locator('canvas.viewport-canvas');
const shot = () => canvas().screenshot();
const viewport = () => page.locator('.viewport');
const slider = (name) => page.getByRole('slider', { name, exact: true });
const take = cmuTakes().find((t) => t[0].includes('22_07')) ?? cmuTakes()[0];

const solved = (timeout = 90_000) => waitSolved(page, timeout);
async function solving(timeout = 10_000) {
  await page.waitForFunction(() => document.querySelector('.app')?.dataset.solvePhase === 'solving', null, {
    timeout,
    polling: 20,
  });
}
const metric = async (key, col = 0) => Number(await page.locator(`tr[data-metric="${key}"] td`).nth(col).innerText());
const dataset = () => viewport().evaluate((e) => ({ ...e.dataset }));

before(async () => {
  editor = await openEditor({ pixels: true });
  ({ probe, page, errors } = editor);
});

after(() => closeEditor(editor));

test('demo: the solve streams its windows and the measures show beside the naive retarget', async (t) => {
  await solved();
  const track = page.getByTestId('window-track');
  const windows = Number(await track.getAttribute('data-windows'));
  assert.ok(windows >= 3, `windows on the timeline: ${windows}`);
  assert.equal(Number(await track.getAttribute('data-solved')), windows, 'every window solved');
  assert.ok((await page.locator('.track .keyframe').count()) >= 3, 'keyframe markers');
  const bone = await metric('boneErrorPct'),
    naiveBone = await metric('boneErrorPct', 1);
  t.diagnostic(`bone error ${bone} % (naive ${naiveBone} %)`);
  assert.ok(Number.isFinite(bone) && Number.isFinite(naiveBone));
  for (const key of [
    'contactErrorMm',
    'penetrationMaxMm',
    'referencePenetrationMaxMm',
    'footSlideMm',
    'jointVelocityDiff',
  ]) {
    assert.ok(Number.isFinite(await metric(key)), `${key} shown`);
    assert.ok(Number.isFinite(await metric(key, 1)), `naive ${key} shown`);
  }
  const pen = await metric('penetrationMaxMm'),
    inputPen = await metric('referencePenetrationMaxMm');
  t.diagnostic(`deepest capsule overlap ${pen} mm, in the input ${inputPen} mm`);
  assert.ok(pen <= inputPen + 1, 'no deeper overlap than the input motion has');
  await page.getByRole('img', { name: 'Bone length error over time' }).waitFor();
  await page.getByRole('img', { name: 'Bone error per iteration' }).waitFor();
  await page.getByRole('img', { name: 'Reconstruction error vs keyframes' }).waitFor({ timeout: 20_000 });
  assert.equal(await page.getByTestId('frame-state').getAttribute('data-state'), 'solved');
  saveArtifact('editor-demo-solved.png', await page.screenshot());
});

test('demo: a scale change re-solves while playback goes on, preview first; undo restores it', async (t) => {
  const before0 = await metric('boneErrorPct');
  await page.getByRole('button', { name: 'Play', exact: true }).click();
  const states = new Set();
  const poll = setInterval(async () => {
    try {
      states.add(await page.getByTestId('frame-state').getAttribute('data-state'));
    } catch {
      /* closing */
    }
  }, 30);
  await slider('Lead scale').fill('1.3');
  await solving();
  const f0 = Number(await viewport().getAttribute('data-frame'));
  await page.waitForTimeout(600);
  const f1 = Number(await viewport().getAttribute('data-frame'));
  await solved();
  clearInterval(poll);
  t.diagnostic(`frame ${f0} -> ${f1} during the solve; states seen ${[...states]}`);
  assert.notEqual(f0, f1, 'playback does not stall while the solver works');
  assert.ok(states.has('preview') || states.has('solved'));
  assert.equal(await slider('Lead scale').inputValue(), '1.3');
  const after1 = await metric('boneErrorPct');
  assert.notEqual(after1, before0, 'new measures after the re-solve');
  await page.getByRole('button', { name: 'Pause', exact: true }).click();

  await page.keyboard.press('Control+z');
  assert.equal(
    await slider('Lead scale').inputValue(),
    String(DEMO_SCALES[0]),
    'back to the scale the demo opens with',
  );
  await page.keyboard.press('Control+Shift+z');
  assert.equal(await slider('Lead scale').inputValue(), '1.3');
  await page.keyboard.press('Control+z');
  await solved();
});

test('demo: keyboard plays, pauses and steps', async () => {
  await page.evaluate(() => document.activeElement?.blur());
  const f0 = Number(await viewport().getAttribute('data-frame'));
  await page.keyboard.press('ArrowRight');
  await page.locator(`.viewport[data-frame="${f0 + 1}"]`).waitFor({ timeout: 3000 });
  await page.keyboard.press('ArrowLeft');
  await page.locator(`.viewport[data-frame="${f0}"]`).waitFor({ timeout: 3000 });
  await page.keyboard.press('Space');
  await page.getByRole('button', { name: 'Pause', exact: true }).waitFor({ timeout: 3000 });
  await page.keyboard.press('Space');
  await page.getByRole('button', { name: 'Play', exact: true }).waitFor({ timeout: 3000 });
  await page.getByRole('button', { name: 'Go to start' }).click();
  await page.locator('.viewport[data-frame="0"]').waitFor({ timeout: 3000 });
});

test(
  'demo: the Gauss-Newton solver re-solves within the bone bar; local-global comes back to its own result',
  { timeout: 180_000 },
  async (t) => {
    await slider('Lead scale').fill('1.3'); // the demo opens at DEMO_SCALES: a change starts a solve
    await solving();
    await solved();
    const lg = await metric('boneErrorPct');
    await page.locator('.solver-settings > details.advanced > summary').click(); // the paper's terms are under Advanced
    const solver = page.getByRole('combobox', { name: 'Solver', exact: true });
    await solver.selectOption('gn');
    await solving();
    const t0 = Date.now();
    await solved(150_000);
    const gn = await metric('boneErrorPct');
    t.diagnostic(`bone error at 1.3: local-global ${lg} %, Gauss-Newton ${gn} % (${Date.now() - t0} ms)`);
    // The synthetic embrace this test was written on had local-global stall at 1.0 %, where
    // Gauss-Newton reached 0.47 %; on the CMU arm wrestle both converge (0.13 / 0.16 % measured),
    // each to its own minimum of the objective: what must hold is a real re-solve with the other
    // solver, within the bone bar, and the local-global result again on the way back.
    assert.ok(gn < 0.5, `Gauss-Newton bone error ${gn} % within 0.5 %`);
    assert.notEqual(gn, lg, `the Gauss-Newton run is a new solve (${gn} % against local-global ${lg} %)`);
    await solver.selectOption('lg');
    await solving();
    await solved();
    assert.equal(await metric('boneErrorPct'), lg, 'the same local-global result again');
    await slider('Lead scale').fill(String(DEMO_SCALES[0]));
    await solving();
    await solved();
  },
);

test(
  'demo: "Clean foot skate" holds planted feet still; off, they follow the input again',
  { timeout: 180_000 },
  async () => {
    const slide = await metric('footSlideMaxMm');
    assert.ok(slide > 1, `the demo's planted feet follow its input (${slide} mm)`);
    const toggle = page.getByRole('checkbox', { name: 'Clean foot skate', exact: true });
    assert.equal(await toggle.isChecked(), false, 'off by default');
    await toggle.check();
    await solving();
    await solved();
    assert.ok((await metric('footSlideMaxMm')) < 0.1, 'planted feet held still');
    await toggle.uncheck();
    await solving();
    await solved();
    assert.equal(await metric('footSlideMaxMm'), slide, 'the same result again');
  },
);

test('demo: ghost, collision capsules, planted feet and centre of gravity draw over the figures', async (t) => {
  await page.getByRole('slider', { name: 'Timeline' }).fill('60');
  await page.locator('.viewport[data-frame="60"]').waitFor();
  await page.waitForTimeout(150);
  const plain = await shot();
  for (const name of [
    'Original motion (ghost)',
    'Collision capsules',
    'Planted feet',
    'Centre of gravity and support',
  ]) {
    await page.getByRole('checkbox', { name }).check();
  }
  await page.waitForFunction(() => Number(document.querySelector('.viewport')?.dataset.balance) >= 2, null, {
    timeout: 5000,
    polling: 50,
  });
  const d = await dataset();
  t.diagnostic(JSON.stringify(d));
  assert.ok(Number(d.ghosts) >= 2, 'ghosts drawn');
  assert.ok(Number(d.capsules) > 10, 'capsules drawn');
  assert.ok(Number(d.balance) >= 2, 'CoG drawn');
  assert.ok(Number(d.plants) >= 1, 'planted feet drawn');
  await page.waitForTimeout(200);
  const layered = await shot();
  const diff = await probe.diff(plain, layered);
  assert.ok(diff.fraction > 0.01, `the layers change the picture (${diff.fraction})`);
  saveArtifact('editor-demo-layers.png', await page.screenshot());
  for (const name of [
    'Original motion (ghost)',
    'Collision capsules',
    'Planted feet',
    'Centre of gravity and support',
  ]) {
    await page.getByRole('checkbox', { name }).uncheck();
  }
  await page.getByRole('button', { name: 'Reset camera' }).click();
});

test('a bad file says which file and what is wrong, and the scene stays as it was', async () => {
  const title = await page.locator('.scene-title').innerText();
  await page
    .getByLabel('Open clips')
    .setInputFiles([
      { name: 'broken.bvh', mimeType: 'text/plain', buffer: Buffer.from('HIERARCHY\nROOT Hips\n{\n OFFSET 0 0\n') },
    ]);
  const msg = page.getByTestId('message');
  await msg.waitFor({ timeout: 5000 });
  const text = await msg.innerText();
  assert.match(text, /broken\.bvh/);
  assert.match(text, /expected|OFFSET|line/i);
  assert.equal(await page.locator('.scene-title').innerText(), title);
  assert.equal(await viewport().getAttribute('data-characters'), '2');
  await page.getByRole('button', { name: 'Dismiss message' }).click();
});

test('CMU take: both files through "Open clips", scales 1.1 / 0.9, metrics appear', { timeout: 180_000 }, async (t) => {
  await page.getByLabel('Open clips').setInputFiles(take);
  const [a, b] = take.map((f) => path.basename(f, '.bvh'));
  await page.locator('.scene-title', { hasText: path.basename(take[1]) }).waitFor({ timeout: 30_000 });
  await slider(`${a} scale`).waitFor();
  await slider(`${a} scale`).fill('1.1');
  await slider(`${b} scale`).fill('0.9');
  const t0 = Date.now();
  await page
    .locator('[data-testid="measures"][data-scale="1.1,0.9"][data-stale="false"]')
    .waitFor({ timeout: 150_000 });
  await solved(150_000);
  t.diagnostic(`CMU solve done ${Date.now() - t0} ms after the scale change`);
  assert.ok(Number.isFinite(await metric('boneErrorPct')));
  assert.ok(Number.isFinite(await metric('contactErrorMm')));
  assert.equal(await viewport().getAttribute('data-characters'), '2');
  saveArtifact('editor-cmu-solved.png', await page.screenshot());
});

test(
  'CMU take: drag a hand with the gizmo adds an edit that re-solves; undo removes it',
  { timeout: 180_000 },
  async (t) => {
    const ch = parseBVH(fs.readFileSync(take[0], 'utf8'), { file: path.basename(take[0]) });
    const hand = ch.joints.findIndex((j) => j.name === 'LeftHand');
    assert.ok(hand > 0);
    await page.getByRole('slider', { name: 'Timeline' }).fill('40');
    await page.locator('.viewport[data-frame="40"]').waitFor();
    await page.waitForTimeout(200);
    const box = await canvas().boundingBox();
    const p = await page.evaluate(([c, j]) => window.duetView.projectJoint(c, j), [0, hand]);
    const x = box.x + p.x,
      y = box.y + p.y;
    await page.mouse.click(x, y);
    await page.locator(`.viewport[data-selection="0:${hand}"]`).waitFor({ timeout: 5000 });
    await page.waitForTimeout(150);
    const beforeDrag = await shot();
    await page.mouse.move(x + 1, y + 1);
    await page.mouse.move(x, y);
    await page.mouse.down();
    for (let k = 1; k <= 10; k++) await page.mouse.move(x + 3 * k, y - 5 * k);
    await page.mouse.up();
    const rows = page.locator('.edit-list li');
    await rows.first().waitFor({ timeout: 5000 });
    assert.equal(await rows.count(), 1);
    assert.match(await rows.first().innerText(), /LeftHand @ 40/);
    assert.ok((await page.locator('.track .edit-mark').count()) === 1, 'edit marker on the timeline');
    await solving(10_000).catch(() => {});
    await solved(150_000);
    await page.waitForTimeout(200);
    const afterDrag = await shot();
    const diff = await probe.diff(beforeDrag, afterDrag);
    t.diagnostic(`the edit changed ${diff.fraction.toFixed(4)} of the canvas`);
    assert.ok(diff.fraction > 0.0005, 'the edited pose is drawn');
    saveArtifact('editor-cmu-edit.png', await page.screenshot());

    await page.keyboard.press('Control+z');
    await page.locator('.edit-list').waitFor({ state: 'detached', timeout: 5000 });
    assert.equal(await page.locator('.track .edit-mark').count(), 0);
    await solved(150_000);
  },
);

test('CMU take: Export BVH downloads one file per character with the scaled bones', { timeout: 120_000 }, async () => {
  const scales = [1.1, 0.9];
  const downloads = await downloadsOf(page, 'Export BVH', 2);
  const names = downloads.map((d) => d.suggestedFilename()).sort();
  const exported = (f) => `${path.basename(f, '.bvh')}_retargeted.bvh`; // never the input's own name
  assert.deepEqual(names, take.map(exported).sort());
  for (const d of downloads) {
    const text = fs.readFileSync(await d.path(), 'utf8');
    const out = parseBVH(text, { file: d.suggestedFilename() });
    const i = take.findIndex((f) => exported(f) === d.suggestedFilename());
    const ref = parseBVH(fs.readFileSync(take[i], 'utf8'), { file: path.basename(take[i]) });
    assert.equal(out.joints.length, ref.joints.length);
    let worst = 0;
    ref.joints.forEach((j, k) => {
      if (j.parent < 0) return;
      for (let a = 0; a < 3; a++) worst = Math.max(worst, Math.abs(out.joints[k].offset[a] - j.offset[a] * scales[i]));
    });
    assert.ok(worst <= 1e-6, `${d.suggestedFilename()}: offsets are the reference's x ${scales[i]} (worst ${worst})`);
    assert.ok(out.frameCount > 50, `the motion is there (${out.frameCount} frames)`);
  }
});

test('CMU take: Export glTF downloads one binary glTF with the animation', { timeout: 120_000 }, async () => {
  const [d] = await Promise.all([
    page.waitForEvent('download', { timeout: 60_000 }),
    page.getByRole('button', { name: 'Export glTF' }).click(),
  ]);
  assert.match(d.suggestedFilename(), /\.glb$/);
  const buf = fs.readFileSync(await d.path());
  assert.equal(buf.subarray(0, 4).toString('latin1'), 'glTF');
  const jsonLength = buf.readUInt32LE(12);
  const gltf = JSON.parse(buf.subarray(20, 20 + jsonLength).toString('utf8'));
  assert.equal(gltf.animations.length, 1);
  assert.ok(gltf.animations[0].channels.length > 40, 'a channel per animated joint');
  assert.ok(gltf.nodes.length > 60 && gltf.meshes.length > 0);
});

test('Share makes a link for the finished result', async () => {
  await page.getByRole('button', { name: 'Share', exact: true }).click();
  const field = page.getByRole('textbox', { name: 'Share link' });
  await field.waitFor({ timeout: 30_000 });
  assert.match(await field.inputValue(), /\/s\/[A-Za-z0-9_-]{22}#frame=\d+$/);
});

test('no page errors or failed requests', () => {
  assert.deepEqual(errors, []);
});

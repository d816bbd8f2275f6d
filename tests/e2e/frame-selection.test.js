// End-to-end: F frames the selection (issue #17), on the demo in Chromium. A joint selected on
// the canvas, the focus on a slider, F: the camera target is the joint as drawn (1 mm), the
// camera closer than the clip's framing, the slider untouched; Esc, F: the target is the centre
// of every joint of both characters, the distance grown to fit them.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { openEditor, closeEditor, waitSolved } from './helpers/editor.js';

const TOLERANCE_M = 1e-3;
let editor, page;
const camera = () => page.evaluate(() => window.duetView.camera());
const distance = (c) => Math.hypot(...c.position.map((p, i) => p - c.target[i]));
const far = (a, b) => Math.max(...a.map((v, i) => Math.abs(v - b[i])));

before(async () => {
  editor = await openEditor();
  page = editor.page;
});

after(async () => {
  await closeEditor(editor);
});

test('F with the focus on a slider puts the camera on the selected joint', { timeout: 180_000 }, async () => {
  await waitSolved(page, 150_000);
  await page.getByRole('slider', { name: 'Timeline' }).fill('30');
  await page.locator('.viewport[data-frame="30"]').waitFor({ timeout: 3000 });
  const box = await page.locator('canvas.viewport-canvas').boundingBox();
  const p = await page.evaluate(() => window.duetView.projectJoint(0, 0));
  await page.mouse.click(box.x + p.x, box.y + p.y);
  await page.locator('.viewport[data-selection="0:0"]').waitFor({ timeout: 5000 });
  const before = await camera();
  const joint = (await page.evaluate(() => window.duetView.jointPosition(0, 0))).shown;
  assert.ok(far(before.target, joint) > 0.05, `the target starts away from the joint (${before.target} vs ${joint})`);
  const s = page.getByRole('slider', { name: 'Lead scale', exact: true });
  const value = await s.inputValue();
  await s.focus();
  await page.keyboard.press('f');
  await page.waitForFunction((j) => {
    const t = window.duetView.camera().target;
    return t.every((v, i) => Math.abs(v - j[i]) < 1e-3);
  }, joint);
  const after = await camera();
  assert.ok(far(after.target, joint) < TOLERANCE_M, `target ${after.target} at the joint ${joint}`);
  assert.ok(distance(after) < distance(before), `closer: ${distance(after)} m < ${distance(before)} m`);
  assert.equal(await s.inputValue(), value, 'the slider did not take the key');
});

test('F with nothing selected frames both characters', async () => {
  await page.keyboard.press('Escape');
  await page.locator('.viewport[data-selection=""]').waitFor({ timeout: 3000 });
  const near = await camera();
  const all = await page.evaluate(() => {
    const out = [];
    for (let c = 0; c < 2; c++)
      for (let j = 0; ; j++) {
        const q = window.duetView.jointPosition(c, j);
        if (!q) break;
        out.push(q.shown);
      }
    return out;
  });
  assert.ok(all.length > 20, `${all.length} joints`);
  const lo = [0, 1, 2].map((i) => Math.min(...all.map((q) => q[i])));
  const hi = [0, 1, 2].map((i) => Math.max(...all.map((q) => q[i])));
  const centre = lo.map((v, i) => (v + hi[i]) / 2);
  await page.keyboard.press('F');
  await page.waitForFunction((c) => {
    const t = window.duetView.camera().target;
    return t.every((v, i) => Math.abs(v - c[i]) < 1e-3);
  }, centre);
  const after = await camera();
  assert.ok(far(after.target, centre) < TOLERANCE_M, `target ${after.target} at the pair's centre ${centre}`);
  assert.ok(distance(after) > distance(near), `farther to fit both: ${distance(after)} m > ${distance(near)} m`);
});

// End-to-end: the play range (issue #17), on the demo in Chromium. In at 20 and out at 40 set
// with I and O (focus on the Timeline slider, which does not take the keys); the range is drawn
// over the tracks; a second and more of playback stays within [20, 40] and loops back to 20;
// Home/End jump to in/out; the In/Out buttons set them at the playhead; Clear drops the range
// and Home goes to frame 0 again.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { openEditor, closeEditor } from './helpers/editor.js';

const IN = 20,
  OUT = 40;
let editor, page;
const timeline = () => page.getByRole('slider', { name: 'Timeline' });
const frameNow = async () => Number(await page.locator('.viewport').getAttribute('data-frame'));
const atFrame = (f) => page.locator(`.viewport[data-frame="${f}"]`).waitFor({ timeout: 3000 });
const rangeOf = async () => {
  const r = page.getByTestId('play-range');
  return [await r.getAttribute('data-in'), await r.getAttribute('data-out')];
};

before(async () => {
  editor = await openEditor();
  page = editor.page;
});

after(async () => {
  await closeEditor(editor);
});

test(
  'I and O set the range; playback stays within it and loops; Home/End go to in/out',
  { timeout: 60_000 },
  async (t) => {
    await timeline().fill(String(IN));
    await atFrame(IN);
    await timeline().focus();
    await page.keyboard.press('i');
    await timeline().fill(String(OUT));
    await atFrame(OUT);
    await page.keyboard.press('o');
    assert.deepEqual(await rangeOf(), [String(IN), String(OUT)]);
    assert.equal(await page.locator('.play-range').count(), 1, 'the range is drawn on the timeline');
    await page.keyboard.press('Home');
    await atFrame(IN);
    await page.keyboard.press('End');
    await atFrame(OUT);
    await page.keyboard.press('Space');
    await page.getByRole('button', { name: 'Pause', exact: true }).waitFor({ timeout: 3000 });
    const seen = [];
    const t0 = Date.now();
    while (Date.now() - t0 < 1500) {
      seen.push(await frameNow());
      await page.waitForTimeout(30);
    }
    await page.keyboard.press('Space');
    t.diagnostic(`frames seen while playing: ${seen.join(' ')}`);
    assert.ok(
      seen.every((f) => f >= IN && f <= OUT),
      `every frame within [${IN}, ${OUT}]`,
    );
    assert.ok(new Set(seen).size > 3, 'it played');
    assert.ok(
      seen.some((f, i) => i > 0 && f < seen[i - 1]),
      'it looped back to the in',
    );
  },
);

test('the In/Out buttons set the range at the playhead; Clear drops it', async () => {
  await page.getByRole('button', { name: 'Play', exact: true }).waitFor({ timeout: 3000 });
  await timeline().fill('10');
  await atFrame(10);
  await page.getByRole('button', { name: 'In', exact: true }).click();
  assert.deepEqual(await rangeOf(), ['10', String(OUT)]);
  await timeline().fill('50');
  await atFrame(50);
  await page.getByRole('button', { name: 'Out', exact: true }).click();
  assert.deepEqual(await rangeOf(), ['10', '50']);
  await page.getByRole('button', { name: 'Clear play range' }).click();
  assert.deepEqual(await rangeOf(), ['', '']);
  assert.equal(await page.locator('.play-range').count(), 0);
  await timeline().focus();
  await page.keyboard.press('Home');
  await atFrame(0);
  assert.deepEqual(editor.errors, []);
});

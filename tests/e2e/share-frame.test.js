// End-to-end: a share link opens at the frame it was shared from (issue #17). The demo, solved;
// the playhead typed to frame K; Share: the link ends in #frame=K; opened in a fresh browser
// context it shows the stored result with the frame counter at K. The same link without the
// fragment (as links made before it) opens at frame 0.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { openEditor, closeEditor, waitSolved } from './helpers/editor.js';
import { openPage } from './helpers/browser.js';

const K = 57;
let editor;
let link;

const counter = (page) => page.getByRole('textbox', { name: 'Frame', exact: true });
const frameNow = async (page) => Number(await page.locator('.viewport').getAttribute('data-frame'));
const atFrame = (page, f, timeout = 10_000) => page.locator(`.viewport[data-frame="${f}"]`).waitFor({ timeout });

before(async () => {
  editor = await openEditor();
});

after(async () => {
  await closeEditor(editor);
});

test('Share at frame K makes a link that names K', { timeout: 240_000 }, async () => {
  const { page } = editor;
  await waitSolved(page, 180_000);
  await counter(page).fill(String(K));
  await counter(page).press('Enter');
  await atFrame(page, K);
  await page.getByRole('button', { name: 'Share', exact: true }).click();
  const field = page.getByRole('textbox', { name: 'Share link' });
  await field.waitFor({ timeout: 60_000 });
  link = await field.inputValue();
  assert.match(link, new RegExp(`/s/[A-Za-z0-9_-]{22}#frame=${K}$`), link);
});

test('the link in a fresh context opens at frame K; without the fragment at 0', { timeout: 120_000 }, async () => {
  assert.ok(link, 'a link from the first test');
  for (const [url, want] of [
    [link, K],
    [link.replace(/#.*$/, ''), 0],
  ]) {
    const other = await openPage(editor.browser, url);
    try {
      const { page } = other;
      await page.locator('.app[data-scene-state="ready"][data-result="stored"]').waitFor({ timeout: 60_000 });
      await atFrame(page, want);
      assert.equal(await counter(page).inputValue(), String(want), `the frame counter shows ${want} for ${url}`);
      assert.equal(await frameNow(page), want);
      assert.deepEqual(other.errors, []);
    } finally {
      await other.context.close();
    }
  }
});

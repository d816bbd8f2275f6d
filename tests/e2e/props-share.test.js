// End-to-end: a prop survives a share link (issue 18). The real server and Chromium on the demo:
// "Add prop" with a moving box, solve, Share; the link opened in a fresh browser context shows
// the prop in the props panel with its kind, draws it (data-props), and draws it where the first
// page drew it after its solve: the drawn mesh's matrix at three frames and the prop's solver
// vertices (the stored float32 track) are compared as numbers, not pixels.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer } from './helpers/server.js';
import { launchBrowser, openPage } from './helpers/browser.js';
import { saveArtifact } from './helpers/artifacts.js';
import { boxFile } from './helpers/prop-box.js';
import { waitSolved } from './helpers/editor.js';

// The drawn matrix is fitted from the stored float32 positions on both pages; the first page's
// own track is float32 too, so the fits agree to rounding (1e-5 m is far below anything drawn).
const TOLERANCE = 1e-5;

let server, browser;
const first = {};
const shared = {};

const solvesOf = (page) => page.locator('.app').evaluate((e) => Number(e.dataset.solves));
const solved = (page, timeout = 150_000) => waitSolved(page, timeout);
async function drawnAt(page, frame) {
  await page.getByRole('slider', { name: 'Timeline' }).fill(String(frame));
  await page.locator(`.viewport[data-frame="${frame}"]`).waitFor({ timeout: 5000 });
  return page.evaluate(() => window.duetView.props());
}
const maxDiff = (a, b) => {
  assert.equal(a.length, b.length, 'same number of values');
  return a.reduce((w, v, i) => Math.max(w, Math.abs(v - b[i])), 0);
};

before(async () => {
  server = await startServer();
  browser = await launchBrowser();
});
after(async () => {
  await browser?.close();
  await server?.stop();
});

test('a solved scene with a prop is shared', { timeout: 300_000 }, async (t) => {
  Object.assign(first, await openPage(browser, `${server.url}/`));
  const { page } = first;
  await page.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 60_000 });
  await solved(page);
  const n0 = await solvesOf(page);
  first.bodies = (await page.evaluate(() => window.duetView.track())).vertices; // the vertices before the prop's
  await page.getByTestId('prop-file').setInputFiles(boxFile());
  await page.getByTestId('prop-card').waitFor({ timeout: 20_000 });
  await page.waitForFunction((n) => Number(document.querySelector('.app')?.dataset.solves) > n, n0, {
    timeout: 60_000,
  });
  await solved(page);
  assert.equal(await page.locator('.viewport').getAttribute('data-props'), '1', 'the box is drawn');
  first.track = await page.evaluate(() => window.duetView.track());
  const max = Number(await page.getByRole('slider', { name: 'Timeline' }).getAttribute('max'));
  first.frames = [0, Math.floor(max / 2), max];
  first.drawn = [];
  for (const f of first.frames) first.drawn.push(await drawnAt(page, f));
  const moved = maxDiff(first.drawn[0][0].matrix.slice(12, 15), first.drawn[1][0].matrix.slice(12, 15));
  assert.ok(moved > 0.01, `the drawn box moves between frames (${moved} m)`);

  await page.getByRole('button', { name: 'Share', exact: true }).click();
  const field = page.getByRole('textbox', { name: 'Share link' });
  await field.waitFor({ timeout: 180_000 });
  first.link = await field.inputValue();
  const id = first.link.replace(/^.*\/s\//, '');
  const body = await (await fetch(`${server.url}/api/shares/${id}`)).json();
  assert.deepEqual(
    body.scene.props?.map((p) => [p.name, p.kind]),
    [['box', 'moving']],
    'the share holds the prop',
  );
  assert.equal(body.result.vertices, first.track.vertices, 'the stored result has the prop vertices');
  t.diagnostic(`link ${first.link}; ${first.track.frames} frames x ${first.track.vertices} vertices`);
});

test('the link in a fresh context draws the prop at the same solved position', { timeout: 120_000 }, async (t) => {
  assert.ok(first.link, 'a link from the first test');
  Object.assign(shared, await openPage(browser, first.link));
  const { page, errors } = shared;
  await page.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 60_000 });
  // the stored result shows, or the page gives up on it and solves (the bug this test found: the
  // share's props did not reach the scene, so the stored result did not fit it)
  await page.waitForFunction(
    () => ['stored', 'solving'].includes(document.querySelector('.app')?.dataset.result),
    null,
    {
      timeout: 60_000,
    },
  );
  const data = await page.locator('.app').evaluate((e) => ({ ...e.dataset }));
  const message = await page.getByTestId('message').allInnerTexts();
  assert.equal(data.result, 'stored', `the stored result is shown: ${JSON.stringify({ data, message, errors })}`);
  await page.getByTestId('prop-card').waitFor({ timeout: 20_000 });
  assert.equal(await page.getByLabel('box kind').inputValue(), 'moving');
  await page.locator('.viewport[data-props="1"]').waitFor({ timeout: 20_000 });
  const stored = await page.evaluate(() => window.duetView.track());
  assert.equal(stored.vertices, first.track.vertices);
  assert.equal(stored.frames, first.track.frames);
  // the prop's sample points are the solver vertices after the bodies': the stored ones, bit for bit
  const V = stored.vertices;
  const propPoints = (tr) =>
    Array.from({ length: tr.frames }, (_, f) => tr.positions.slice((f * V + first.bodies) * 3, (f + 1) * V * 3)).flat();
  assert.equal(maxDiff(propPoints(stored), propPoints(first.track)), 0, "the prop's solved points, bit for bit");
  let worst = 0;
  for (let k = 0; k < first.frames.length; k++) {
    const drawn = await drawnAt(page, first.frames[k]);
    assert.deepEqual(
      drawn.map((p) => [p.name, p.kind]),
      [['box', 'moving']],
    );
    assert.deepEqual(drawn[0].box, first.drawn[k][0].box, 'the same box');
    worst = Math.max(worst, maxDiff(drawn[0].matrix, first.drawn[k][0].matrix));
  }
  t.diagnostic(`drawn prop matrix, shared vs first page: max |d| = ${worst.toExponential(2)}`);
  assert.ok(worst <= TOLERANCE, `drawn where the first page drew it (${worst})`);
  assert.equal(await page.locator('.app').evaluate((e) => e.dataset.solves), '0', 'no solve was started');
  saveArtifact('props-share-opened.png', await page.screenshot());
  assert.deepEqual(errors, [], 'no page errors');
});

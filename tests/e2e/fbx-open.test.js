// End-to-end: the editor opens FBX the way it opens BVH (issue 7): a two-skeleton FBX gives two
// characters that solve and measure; an FBX without a skeleton says which file and what is wrong.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { startServer } from './helpers/server.js';
import { launchBrowser, openPage } from './helpers/browser.js';
import { saveArtifact } from './helpers/artifacts.js';
import { repoRoot } from '../data-dir.js';

const FIXTURES = path.join(repoRoot, 'tests/fixtures/fbx');
let server, browser, page, errors;

before(async () => {
  server = await startServer();
  browser = await launchBrowser();
  ({ page, errors } = await openPage(browser, `${server.url}/`));
  await page.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 60_000 });
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

test('a two-skeleton FBX opens as two characters and solves', async () => {
  await page.getByLabel('Open clips').setInputFiles(path.join(FIXTURES, 'demo-duet.fbx'));
  await page.getByRole('slider', { name: 'demo-lead scale', exact: true }).waitFor({ timeout: 30_000 });
  await page.getByRole('slider', { name: 'demo-follow scale', exact: true }).waitFor();
  await page.waitForFunction(
    () =>
      document.querySelector('.app')?.dataset.solvePhase === 'done' &&
      document.querySelector('[data-testid="measures"]')?.dataset.stale === 'false',
    null,
    { timeout: 90_000, polling: 50 },
  );
  const bone = Number(await page.locator('tr[data-metric="boneErrorPct"] td').first().innerText());
  assert.ok(Number.isFinite(bone) && bone >= 0, `bone error shown: ${bone}`);
  await saveArtifact('fbx-open.png', await page.screenshot());
  assert.deepEqual(
    errors.filter((e) => !/favicon/.test(e)),
    [],
  );
});

test('an FBX without a skeleton names the file and the problem, and the scene stays', async () => {
  await page.getByLabel('Open clips').setInputFiles(path.join(FIXTURES, 'no-skeleton.fbx'));
  const msg = page.getByRole('alert');
  await msg.waitFor({ timeout: 20_000 });
  const text = await msg.innerText();
  assert.match(text, /no-skeleton\.fbx/);
  assert.match(text, /skeleton/i);
  assert.ok(
    await page.getByRole('slider', { name: 'demo-lead scale', exact: true }).isVisible(),
    'the previous scene is still open',
  );
});

test('an FBX with two takes offers both, and choosing the other reads it', async () => {
  await page.getByLabel('Open clips').setInputFiles(path.join(FIXTURES, 'demo-lead-takes-zup.fbx'));
  const picker = page.getByRole('combobox', { name: 'demo-lead-takes-zup.fbx take', exact: true });
  await picker.waitFor({ timeout: 30_000 });
  const options = await picker.locator('option').allInnerTexts();
  assert.equal(options.length, 2);
  assert.equal(await picker.inputValue(), options[0], 'the first take by default');
  await page.waitForFunction(() => document.querySelector('.app')?.dataset.solvePhase === 'done', null, {
    timeout: 90_000,
    polling: 50,
  });
  const first = await page.evaluate(() => window.duetView.positions(0));
  await picker.selectOption(options[1]);
  await page.waitForFunction((name) => document.querySelector('[aria-label$=" take"]')?.value === name, options[1], {
    timeout: 30_000,
  });
  await page.waitForFunction(() => document.querySelector('.app')?.dataset.solvePhase === 'done', null, {
    timeout: 90_000,
    polling: 50,
  });
  const second = await page.evaluate(() => window.duetView.positions(0));
  let worst = 0;
  for (let i = 0; i < first.length; i++) worst = Math.max(worst, Math.abs(first[i] - second[i]));
  assert.ok(worst > 0.01, `the reversed take starts elsewhere (moved ${worst} m)`);
});

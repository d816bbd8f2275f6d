// End-to-end: the performers' own characters (issue #11), the files side. The real server and
// Chromium on the demo scene with the mannequin GLB as Lead's target: bad files (no skeleton,
// not a humanoid, 300,000 vertices) say why and leave the scene and the target as they were; a
// GLB with an unskinned mesh is a skeleton-only target; a phone-sized characters panel fits.
// Screenshots go to tests/artifacts/targets-*.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { openPage } from './helpers/browser.js';
import { closeEditor, openEditor, waitSolved } from './helpers/editor.js';
import { saveArtifact } from './helpers/artifacts.js';
import { repoRoot } from '../data-dir.js';
import { bigRigGLB } from '../../scripts/make-big-rig.mjs';

const RIGS = path.join(repoRoot, 'tests/fixtures/rigs');
const rigFile = (name) => path.join(RIGS, name);
let editor, server, browser, page, errors;
const view = () => page.locator('.viewport').evaluate((e) => ({ ...e.dataset }));
const appData = () => page.locator('.app').evaluate((e) => ({ ...e.dataset }));
const targetCard = (name) => page.getByTestId(`target-${name}`);
const solved = (timeout = 120_000) => waitSolved(page, timeout);

before(async () => {
  editor = await openEditor();
  ({ server, browser, page, errors } = editor);
  await solved();
  await page.getByLabel('Lead target character').setInputFiles(rigFile('mannequin.glb'));
  await page.locator('[data-testid="target-Lead"][data-target="mannequin.glb"]').waitFor({ timeout: 60_000 });
});

after(() => closeEditor(editor));

test(
  'bad character files say why and leave the scene and the targets as they were',
  {
    timeout: 180_000,
  },
  async (t) => {
    const before1 = { title: await page.locator('.scene-title').innerText(), view: await view() };
    const msg = page.getByTestId('message');
    const tryFile = async (file, pattern) => {
      await page.getByLabel('Lead target character').setInputFiles(file);
      await page.waitForFunction(
        (re) => new RegExp(re).test(document.querySelector('[data-testid="message"]')?.textContent ?? ''),
        pattern.source,
        { timeout: 60_000 },
      );
      const text = await msg.innerText();
      t.diagnostic(text);
      const kept = await targetCard('Lead').getAttribute('data-target');
      assert.equal(kept, 'mannequin.glb', `${path.basename(file)}: the target stays`);
      assert.equal((await appData()).sceneState, 'ready');
      assert.equal(await page.locator('.scene-title').innerText(), before1.title, 'the scene stays');
      assert.equal((await view()).characters, '2');
      return text;
    };
    assert.match(
      await tryFile(rigFile('no-skeleton.glb'), /no-skeleton\.glb has no skeleton/),
      /load a rigged character/,
    );
    assert.match(await tryFile(rigFile('snake.glb'), /not a humanoid skeleton/), /snake.*found no hips/);
    const big = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'duet-big-')), 'big.glb');
    fs.writeFileSync(big, bigRigGLB(300_000));
    const t0 = Date.now();
    assert.match(await tryFile(big, /big\.glb has 300000 vertices/), /limit is 200000/);
    t.diagnostic(`300,000 vertices refused in ${Date.now() - t0} ms`);
    fs.rmSync(path.dirname(big), { recursive: true, force: true });
    saveArtifact('targets-bad-file.png', await page.screenshot());
    // a GLB whose mesh is not skinned: the skeleton is a target, the message says the body is left out
    await page.getByLabel('Follow target character').setInputFiles(rigFile('no-skin.glb'));
    await page.locator('[data-testid="target-Follow"][data-target="no-skin.glb"]').waitFor({ timeout: 30_000 });
    assert.match(await msg.innerText(), /no-skin\.glb: 25 joints, no mesh \(the mesh is not skinned to the skeleton/);
    assert.equal(await targetCard('Lead').getAttribute('data-target'), 'mannequin.glb');
    await solved(150_000);
    await page.waitForFunction(
      () =>
        document.querySelector('.viewport')?.dataset.targets === '2' &&
        document.querySelector('.viewport')?.dataset.skinned === '1',
      null,
      { timeout: 60_000 },
    );
    saveArtifact('targets-no-skin.png', await page.screenshot());
  },
);

test(
  'phone-sized viewport: the characters panel with a target loaded fits, no horizontal scroll',
  {
    timeout: 120_000,
  },
  async () => {
    const phone = await openPage(browser, `${server.url}/`, {
      viewport: { width: 390, height: 844 },
      deviceScaleFactor: 2,
    });
    try {
      const p = phone.page;
      await p.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 60_000 });
      await p.getByLabel('Lead target character').setInputFiles(rigFile('mannequin.glb'));
      await p.locator('[data-testid="target-Lead"][data-target="mannequin.glb"]').waitFor({ timeout: 60_000 });
      await p.getByTestId('target-Lead').getByText('Joint mapping').click();
      const table = p.getByTestId('mapping-Lead');
      await table.waitFor();
      await table.scrollIntoViewIfNeeded();
      const widths = await p.evaluate(() => ({
        doc: document.documentElement.scrollWidth,
        body: document.body.scrollWidth,
        inner: window.innerWidth,
      }));
      const fits = widths.doc <= widths.inner && widths.body <= widths.inner;
      assert.ok(fits, `no sideways scroll: ${JSON.stringify(widths)}`);
      const box = await table.boundingBox();
      assert.ok(box.x >= 0 && box.x + box.width <= 390 + 0.5, `the mapping table fits: ${JSON.stringify(box)}`);
      // the panel is not squeezed: the whole table is laid out (the page scrolls down to it)
      assert.ok(box.height > 25 * 18, `every row of the table has its height: ${JSON.stringify(box)}`);
      const select = await p.getByLabel('Lead pelvis source').boundingBox();
      assert.ok(select.width >= 80 && select.x + select.width <= 390, `usable dropdowns: ${JSON.stringify(select)}`);
      saveArtifact('targets-phone.png', await p.screenshot());
      saveArtifact('targets-phone-panel.png', await p.locator('section[aria-label="Characters"]').screenshot());
      assert.deepEqual(phone.errors, []);
    } finally {
      await phone.context.close();
    }
  },
);

test('no page errors or failed requests', () => {
  assert.deepEqual(errors, []);
});

// End-to-end: first use (issue #17), on the real server and Chromium. The demo opens already
// retargeted (DEMO_SCALES) and its result beats the naive retarget on the measures, whose rows
// say what they measure; the transport keys win over a focused slider, toggle or the canvas;
// the frame counter and the scale fields take typed values; |< >| [ ] and the window strip
// seek; exports do not take the inputs' names. A page without the demo shows the drop hint
// (highlighted on drag-over). Screenshots: tests/artifacts/first-use-*.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { saveArtifact } from './helpers/artifacts.js';
import { DEMO_PAIR, DEMO_SCALES } from '../../core/demo/demo-defaults.js';
import { exportName, sceneStem } from '../../web/src/app/download.js';
import { openEditor, closeEditor, waitSolved } from './helpers/editor.js';
import { openPage } from './helpers/browser.js';

let server, browser, page;
const slider = (name) => page.getByRole('slider', { name, exact: true });
const field = (name) => page.getByRole('spinbutton', { name, exact: true });
const frameNow = async () => Number(await page.locator('.viewport').getAttribute('data-frame'));
const atFrame = (f) => page.locator(`.viewport[data-frame="${f}"]`).waitFor({ timeout: 3000 });
const solves = async () => Number(await page.locator('.app').getAttribute('data-solves'));
const lastFrame = async () => Number((await page.getByTestId('frame-readout').innerText()).match(/\/\s*(\d+)/)[1]);
const metric = async (key, col) => Number(await page.locator(`tr[data-metric="${key}"] td`).nth(col).innerText());

const solved = (timeout = 120_000) => waitSolved(page, timeout);

let editor;
before(async () => {
  editor = await openEditor();
  ({ server, browser, page } = editor);
});

after(() => closeEditor(editor));

test('the demo opens retargeted and the result beats naive on the measures', { timeout: 180_000 }, async (t) => {
  assert.equal(await slider('Lead scale').inputValue(), String(DEMO_SCALES[0]));
  assert.equal(await slider('Follow scale').inputValue(), String(DEMO_SCALES[1]));
  assert.equal(await field('Lead scale value').inputValue(), DEMO_SCALES[0].toFixed(2), 'the typed field shows it');
  await page.locator(`[data-testid="measures"][data-scale="${DEMO_SCALES.join(',')}"]`).waitFor({ timeout: 120_000 });
  await solved();
  assert.match(await page.getByTestId('pitch').innerText(), /two-person motion capture to new body sizes/);
  assert.match(await page.getByTestId('drop-hint').innerText(), /one BVH per performer \(or one FBX with both\)/);
  const contact = await metric('contactErrorMm', 0),
    naiveContact = await metric('contactErrorMm', 1);
  const pen = await metric('penetrationMaxMm', 0),
    naivePen = await metric('penetrationMaxMm', 1);
  t.diagnostic(`contact error ${contact} mm (naive ${naiveContact}), deepest overlap ${pen} mm (naive ${naivePen})`);
  assert.ok(contact < naiveContact, 'the contacts are kept better than by scaling alone');
  assert.ok(pen <= naivePen, 'no deeper overlap than naive');
  const row = page.locator('tr[data-metric="contactErrorMm"]');
  assert.equal(await row.getAttribute('data-verdict'), 'better');
  assert.match(await row.locator('td.verdict').innerText(), /better/, 'said in words, not colour alone');
  saveArtifact('first-use-demo.png', await page.screenshot());
});

test('every measure says what it measures, that lower is better, its unit and how it compares', async () => {
  const rows = await page.locator('table.metrics tbody tr').evaluateAll((trs) =>
    trs.map((tr) => {
      const th = tr.querySelector('th');
      const desc = document.getElementById(th.getAttribute('aria-describedby') ?? '')?.textContent ?? '';
      const tds = tr.querySelectorAll('td');
      return {
        key: tr.dataset.metric,
        title: th.title,
        desc,
        unit: th.querySelector('.dim')?.textContent.trim() ?? '',
        verdict: tr.dataset.verdict,
        word: tds[2].textContent,
        result: Number(tds[0].textContent),
        naive: Number(tds[1].textContent),
      };
    }),
  );
  assert.ok(rows.length >= 10, `${rows.length} rows`);
  for (const r of rows) {
    assert.ok(r.unit, `${r.key} has a unit`);
    assert.ok(r.title.length > 20 && r.desc === r.title, `${r.key}: tooltip and accessible description (${r.title})`);
    if (r.key === 'referencePenetrationMaxMm') {
      assert.equal(r.verdict, 'none');
      assert.match(r.word, /reference/);
      continue;
    }
    assert.match(r.title, /Lower is better/, r.key);
    const expected = r.result < r.naive ? 'better' : r.result > r.naive ? 'worse' : 'same';
    assert.equal(r.verdict, expected, `${r.key}: ${r.result} vs naive ${r.naive}`);
    assert.match(r.word, new RegExp(expected), `${r.key} says "${expected}"`);
  }
});

test('Space, arrows, Shift+arrows, Home and End drive the transport while a scale slider has focus', async () => {
  const s = slider('Lead scale');
  const before = await s.inputValue(),
    runs = await solves();
  await s.focus();
  await page.keyboard.press('Home');
  await atFrame(0);
  await page.keyboard.press('ArrowRight');
  await atFrame(1);
  await page.keyboard.press('Shift+ArrowRight');
  await atFrame(11);
  await page.keyboard.press('ArrowLeft');
  await atFrame(10);
  await page.keyboard.press('End');
  await atFrame(await lastFrame());
  await page.keyboard.press('Space');
  await page.getByRole('button', { name: 'Pause', exact: true }).waitFor({ timeout: 3000 });
  await page.keyboard.press('Space');
  await page.getByRole('button', { name: 'Play', exact: true }).waitFor({ timeout: 3000 });
  assert.equal(await s.inputValue(), before, 'the slider did not move');
  assert.ok(await s.evaluate((e) => e === document.activeElement), 'focus stays on the slider');
  await page.waitForTimeout(300); // a re-solve is debounced 120 ms
  assert.equal(await solves(), runs, 'nothing was re-solved');
});

test('Space plays instead of flipping a focused toggle; text fields keep their keys', async () => {
  const toggle = page.getByRole('checkbox', { name: 'Interaction mesh' });
  const was = await toggle.isChecked();
  await toggle.focus();
  await page.keyboard.press('Space');
  await page.getByRole('button', { name: 'Pause', exact: true }).waitFor({ timeout: 3000 });
  await page.keyboard.press('Space');
  await page.getByRole('button', { name: 'Play', exact: true }).waitFor({ timeout: 3000 });
  assert.equal(await toggle.isChecked(), was, 'the toggle did not flip');
  // from frame 30, not the last: playing on from the last frame wraps to frame 0, which a pause
  // can land on (CI once did), and 0 is what a click of "Go to start" would show
  await page.getByRole('slider', { name: 'Timeline' }).fill('30');
  await atFrame(30);
  await page.getByRole('button', { name: 'Go to start' }).focus();
  await page.keyboard.press('Space'); // on a focused button: plays, does not click "Go to start"
  await page.getByRole('button', { name: 'Pause', exact: true }).waitFor({ timeout: 3000 });
  await page.keyboard.press('Space');
  await page.getByRole('button', { name: 'Play', exact: true }).waitFor({ timeout: 3000 });
  const paused = await frameNow();
  assert.ok(paused >= 30, `the focused button was not clicked (paused at ${paused})`);
  const name = page.getByRole('textbox', { name: 'Character 1 name' });
  const f = await frameNow();
  await name.focus();
  await page.keyboard.press('Home');
  await page.keyboard.press('Space');
  assert.equal(await name.inputValue(), ' Lead', 'the name field took Space (at its start, after Home)');
  assert.equal(await frameNow(), f, 'no seek while typing');
  await name.fill('Lead');
});

test('on the canvas: arrows step, Esc deselects the edited joint', async () => {
  await page.getByRole('slider', { name: 'Timeline' }).fill('30');
  await atFrame(30);
  await page.waitForTimeout(200);
  const box = await page.locator('canvas.viewport-canvas').boundingBox();
  const p = await page.evaluate(() => window.duetView.projectJoint(0, 0));
  await page.mouse.click(box.x + p.x, box.y + p.y);
  await page.locator('.viewport[data-selection="0:0"]').waitFor({ timeout: 5000 });
  await page.keyboard.press('ArrowRight');
  await atFrame(31);
  await page.keyboard.press('Escape');
  await page.locator('.viewport[data-selection=""]').waitFor({ timeout: 3000 });
});

test('the frame counter takes a typed frame; bad input is refused and the frame shown again', async () => {
  const counter = page.getByRole('textbox', { name: 'Frame', exact: true });
  await counter.fill('42');
  await counter.press('Enter');
  await atFrame(42);
  assert.equal(await counter.inputValue(), '42');
  for (const bad of ['abc', '-3', '4.5', String((await lastFrame()) + 1)]) {
    await counter.fill(bad);
    await counter.press('Enter');
    assert.equal(await counter.inputValue(), '42', `"${bad}" refused`);
    assert.equal(await counter.getAttribute('aria-invalid'), 'true');
    assert.equal(await frameNow(), 42);
  }
  await counter.fill('7');
  await counter.press('Enter');
  await atFrame(7);
  assert.equal(await counter.getAttribute('aria-invalid'), 'false');
});

test('|< and >| jump to start and end; [ ] and the buttons to keyframes; the window strip scrubs', async () => {
  const last = await lastFrame();
  await page.getByRole('button', { name: 'Go to end' }).click();
  await atFrame(last);
  await page.getByRole('button', { name: 'Go to start' }).click();
  await atFrame(0);
  const marks = (await page.getByTestId('mark-track').getAttribute('data-marks')).split(',').map(Number);
  assert.ok(marks.length >= 3, `keyframes: ${marks}`);
  const after0 = marks.filter((m) => m > 0);
  await page.evaluate(() => document.activeElement?.blur());
  await page.keyboard.press(']');
  await atFrame(after0[0]);
  await page.getByRole('button', { name: 'Next keyframe or edit' }).click();
  await atFrame(after0[1]);
  await page.keyboard.press('[');
  await atFrame(after0[0]);
  await page.getByRole('button', { name: 'Previous keyframe or edit' }).click();
  await atFrame(marks.filter((m) => m < after0[0]).at(-1));

  const strip = page.getByTestId('window-track');
  const b = await strip.boundingBox();
  await page.mouse.click(b.x + b.width * 0.5, b.y + b.height / 2);
  const mid = await frameNow();
  assert.ok(Math.abs(mid - last / 2) <= 1, `clicked the middle: frame ${mid} of ${last}`);
  await page.mouse.move(b.x + b.width * 0.25, b.y + b.height / 2);
  await page.mouse.down();
  await page.mouse.move(b.x + b.width * 0.75, b.y + b.height / 2, { steps: 4 });
  await page.mouse.up();
  const dragged = await frameNow();
  assert.ok(Math.abs(dragged - 0.75 * last) <= 1, `dragged to three quarters: frame ${dragged}`);
});

test('a typed scale sets the slider (clamped to its range); the height in cm follows', { timeout: 18e4 }, async () => {
  const value = field('Lead scale value');
  const height = page.getByTestId('height-0');
  const cm0 = Number(await height.getAttribute('data-cm'));
  await value.fill('1.35');
  await value.press('Enter');
  assert.equal(await slider('Lead scale').inputValue(), '1.35');
  await page.locator('[data-testid="measures"][data-scale^="1.35,"][data-stale="false"]').waitFor({ timeout: 150_000 });
  const cm1 = Number(await height.getAttribute('data-cm'));
  assert.ok(
    Math.abs(cm1 - (cm0 * 1.35) / DEMO_SCALES[0]) <= 1,
    `height ${cm0} cm at ${DEMO_SCALES[0]} -> ${cm1} cm at 1.35`,
  );
  assert.ok(cm1 > 150 && cm1 < 300, `a human height: ${cm1} cm`);
  await value.fill('7');
  await value.press('Enter');
  assert.equal(await slider('Lead scale').inputValue(), '1.5', 'clamped to the top of the range');
  assert.equal(await value.inputValue(), '1.50');
  await value.fill('1.25');
  await page.getByRole('checkbox', { name: 'Follow the pair' }).focus(); // leaving the field commits too
  assert.equal(await slider('Lead scale').inputValue(), '1.25');
  await value.fill(String(DEMO_SCALES[0]));
  await value.press('Enter');
  await solved(150_000);
});

test('exports are named after the characters and the scene, never as the inputs', { timeout: 120_000 }, async () => {
  const downloads = [];
  page.on('download', (d) => downloads.push(d.suggestedFilename()));
  await page.getByRole('button', { name: 'Export BVH' }).click();
  await page.waitForFunction(() => /Exported .*bvh.*bvh/.test(document.body.innerText), null, { timeout: 60_000 });
  await page.getByRole('button', { name: 'Export glTF' }).click();
  await page.waitForFunction(() => /Exported .*\.glb/.test(document.body.innerText), null, { timeout: 60_000 });
  await page.waitForTimeout(500);
  page.removeAllListeners('download');
  assert.deepEqual(downloads.sort(), [
    exportName(sceneStem(DEMO_PAIR.title), 'glb'),
    'Follow_retargeted.bvh',
    'Lead_retargeted.bvh',
  ]);
  assert.match(downloads[0], /^Demo_rush_up_arm_wrestle/, 'named after the scene');

  // the demo's own clips opened as a user's: they open at 1.00, and the glTF is named after them
  const manifest = await (await fetch(`${server.url}/demo/scene.json`)).json();
  const files = await Promise.all(
    manifest.files.map(async (f) => ({
      name: f,
      mimeType: 'text/plain',
      buffer: Buffer.from(await (await fetch(`${server.url}/demo/${f}`)).arrayBuffer()),
    })),
  );
  await page.getByLabel('Open clips').setInputFiles(files);
  const stems = manifest.files.map((f) => f.replace(/\.bvh$/, ''));
  await slider(`${stems[0]} scale`).waitFor({ timeout: 30_000 });
  assert.equal(await slider(`${stems[0]} scale`).inputValue(), '1', "a user's clips open at 1.00");
  assert.equal(await slider(`${stems[1]} scale`).inputValue(), '1');
  await page.locator('.app[data-result="solving"], .app[data-result="solved"]').waitFor({ timeout: 60_000 });
  const [d] = await Promise.all([
    page.waitForEvent('download', { timeout: 60_000 }),
    page.getByRole('button', { name: 'Export glTF' }).click(),
  ]);
  assert.equal(d.suggestedFilename(), `${stems.join('-')}_retargeted.glb`);
  const [b] = await Promise.all([
    page.waitForEvent('download', { timeout: 60_000 }),
    page.getByRole('button', { name: 'Export BVH' }).click(),
  ]);
  assert.equal(b.suggestedFilename(), `${stems[0]}_retargeted.bvh`);
  assert.ok(!manifest.files.includes(b.suggestedFilename()));
});

test('landing without the demo: the drop hint, highlighted while files are held over the page', async () => {
  const context = await browser.newContext({ viewport: { width: 1280, height: 760 } });
  const p = await context.newPage();
  await p.route('**/demo/scene.json', (r) => r.fulfill({ status: 404, body: 'not here' }));
  await p.goto(`${server.url}/`);
  const hint = p.getByTestId('drop-hint');
  await p.locator('[data-testid="drop-hint"][data-mode="empty"]').waitFor({ timeout: 30_000 });
  assert.match(await hint.innerText(), /Drop one BVH per performer \(or one FBX with both\)/);
  assert.match(await p.getByTestId('pitch').innerText(), /Retargets/);
  saveArtifact('first-use-empty.png', await p.screenshot());
  const drag = (type) =>
    p.evaluate((t) => {
      const dt = new DataTransfer();
      dt.items.add(new File(['x'], 'a.bvh', { type: 'text/plain' }));
      const e = new DragEvent(t, { dataTransfer: dt, bubbles: true, cancelable: true });
      document.querySelector('.viewport').dispatchEvent(e);
    }, type);
  await drag('dragenter');
  await p.locator('.app[data-dragging="true"] [data-testid="drop-hint"][data-mode="dragging"]').waitFor();
  const outline = await p.locator('.viewport').evaluate((e) => getComputedStyle(e).outlineStyle);
  assert.equal(outline, 'dashed', 'the view is outlined while files are held over it');
  saveArtifact('first-use-dragover.png', await p.screenshot());
  await drag('dragleave');
  await p.locator('.app[data-dragging="false"] [data-testid="drop-hint"][data-mode="empty"]').waitFor();
  await context.close();
});

test('phone (390x844): no horizontal scroll, every control at least 24 px', { timeout: 120_000 }, async () => {
  const { page: p, context } = await openPage(browser, `${server.url}/`, { viewport: { width: 390, height: 844 } });
  await p.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 60_000 });
  await p.waitForTimeout(1500);
  saveArtifact('first-use-phone.png', await p.screenshot({ fullPage: true }));
  const width = await p.evaluate(() => document.documentElement.scrollWidth);
  assert.ok(width <= 390, `the page is ${width} px wide`);
  const small = await p.evaluate(() =>
    [...document.querySelectorAll('button, input, select, summary, label.file-button')]
      .filter((e) => !e.classList.contains('visually-hidden') && e.getClientRects().length)
      .map((e) => ({ e, r: e.getBoundingClientRect() }))
      .filter(({ r }) => r.width < 23.5 || r.height < 23.5)
      .map(
        ({ e, r }) =>
          `${e.tagName} ${e.getAttribute('aria-label') ?? e.textContent.trim().slice(0, 20)} ${r.width}x${r.height}`,
      ),
  );
  assert.deepEqual(small, [], 'targets under 24 px');
  await context.close();
});

// End-to-end: a pinned contact in the editor (issue #12's proof of the term table: the pin term,
// wasm/src/solver/terms/pin_contact_term.h). On the demo at its scales 1.2 / 0.85: the Lead's left hand
// clicked in the view, "Pin LeftHand to…", then the Follow's right shoulder (RightArm) clicked; the pin is
// listed, its range set to frames 60-120, and the solved result holds the captured distance (times the
// pair's mean scale, core/solver/pins.js) within PIN_TOLERANCE_MM on every frame of the range, judged on
// the positions the page draws against the demo's input built here. Undo and redo take it away and back;
// a share link reproduces it (listed, same frames, the stored result holding it); its remove button
// removes it. Screenshot: tests/artifacts/pin-solved.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { waitSolved, demoCharacters } from './helpers/editor.js';
import { startServer } from './helpers/server.js';
import { launchBrowser, openPage } from './helpers/browser.js';
import { saveArtifact } from './helpers/artifacts.js';
import { makeScene } from '../../core/scene/scene.js';
import { buildSolverInput } from '../../core/solver/solver-input.js';
import { pinDistanceError } from '../../core/solver/pins.js';
import { DEMO_SCALES } from '../../core/demo/demo-defaults.js';

// the worst frame of the range: the pin's weight (100) against the rest of the objective leaves a few mm
const PIN_TOLERANCE_MM = 15;
const FROM = 60,
  TO = 120;

// the posture-edit test's window: at the default one the view shifts under the pointer on a click
const VIEWPORT = { width: 1366, height: 768 };
let editor, page, input, hand, shoulder;
const solved = (p = page) => waitSolved(p, 180_000);
const pinRows = (p = page) => p.locator('.pin-list li');

const project = (c, j) => page.evaluate(([c, j]) => window.duetView.projectJoint(c, j), [c, j]);

/** Clicks joint j of character c once the view has stopped moving. */
async function clickJoint(c, j) {
  let p = await project(c, j);
  for (let k = 0; k < 50; k++) {
    await page.waitForTimeout(100);
    const q = await project(c, j);
    const still = Math.hypot(q.x - p.x, q.y - p.y) < 0.25;
    p = q;
    if (still) break;
  }
  const box = await page.locator('canvas.viewport-canvas').boundingBox();
  await page.mouse.move(box.x + p.x, box.y + p.y);
  await page.locator(`.viewport[data-hover="${c}:${j}"]`).waitFor({ timeout: 5000 }); // that joint is under the pointer
  await page.mouse.down();
  await page.mouse.up();
}

/** The drawn track's pin error, the pin as the solver has it (vertices of the demo's input). */
async function trackError(p) {
  const t = await p.evaluate(() => window.duetView.track());
  assert.equal(t.frames, input.frames);
  const pin = {
    a: input.vertexInfo.jointToVertex[0][hand],
    b: input.vertexInfo.jointToVertex[1][shoulder],
    from: FROM,
    to: TO,
  };
  return pinDistanceError(input, t.positions, pin, { scale: DEMO_SCALES });
}

before(async () => {
  const server = await startServer();
  const browser = await launchBrowser();
  editor = { server, browser, ...(await openPage(browser, `${server.url}/`, { viewport: VIEWPORT })) };
  ({ page } = editor);
  await page.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 60_000 });
  const characters = await demoCharacters(editor.server.url);
  input = buildSolverInput(makeScene(characters), { fps: 30 });
  hand = characters[0].joints.findIndex((j) => j.name === 'LeftHand');
  shoulder = characters[1].joints.findIndex((j) => j.name === 'RightArm');
  await solved();
});

after(async () => {
  await editor?.browser?.close();
  await editor?.server?.stop();
});

test("a hand pinned to the partner's shoulder holds its distance in the solve", { timeout: 400_000 }, async (t) => {
  const before = await trackError(page);
  await page.getByRole('slider', { name: 'Timeline' }).fill(String(FROM));
  await page.locator(`.viewport[data-frame="${FROM}"]`).waitFor();
  await page.waitForTimeout(200);
  await clickJoint(0, hand);
  await page.locator(`.viewport[data-selection="0:${hand}"]`).waitFor({ timeout: 5000 });
  await page.getByRole('button', { name: 'Pin LeftHand to…' }).click();
  await page.locator('.pin-picking').waitFor();
  await clickJoint(1, shoulder);
  await pinRows().first().waitFor({ timeout: 5000 });
  assert.equal(await pinRows().count(), 1);
  assert.match(await pinRows().first().innerText(), /Lead LeftHand ↔ Follow RightArm/);
  // a new pin covers one second from the playhead; its end is set in the list
  assert.equal(await page.getByLabel('Pin 1 from frame').inputValue(), String(FROM));
  assert.equal(await page.getByLabel('Pin 1 to frame').inputValue(), String(FROM + 30));
  await page.getByLabel('Pin 1 to frame').fill(String(TO));
  await page.waitForFunction(() => document.querySelector('.app')?.dataset.solvePhase === 'solving', null, {
    timeout: 10_000,
    polling: 20,
  });
  await solved();
  const after = await trackError(page);
  t.diagnostic(
    `pinned distance over frames ${FROM}-${TO}: before the pin mean ${before.meanMm.toFixed(1)} mm ` +
      `(max ${before.maxMm.toFixed(1)}), pinned mean ${after.meanMm.toFixed(1)} mm (max ${after.maxMm.toFixed(1)})`,
  );
  assert.equal(after.frames, TO - FROM + 1);
  assert.ok(after.maxMm < PIN_TOLERANCE_MM, `worst frame ${after.maxMm.toFixed(1)} mm`);
  assert.ok(after.meanMm < before.meanMm / 4, 'the pin holds the distance far closer than the solve without it');
  // the panel says so too, from the same figures
  const shown = /held within ([\d.]+) mm/.exec(await page.getByTestId('pin-error').innerText());
  assert.ok(shown && Math.abs(Number(shown[1]) - after.meanMm) < 0.2, `the panel shows ${shown?.[1]} mm`);
  saveArtifact('pin-solved.png', await page.screenshot());

  // Undo takes the range change and the pin away, Redo brings them back
  const undo = page.getByRole('button', { name: 'Undo' }),
    redo = page.getByRole('button', { name: 'Redo' });
  await undo.click();
  assert.equal(await page.getByLabel('Pin 1 to frame').inputValue(), String(FROM + 30));
  await undo.click();
  await pinRows().first().waitFor({ state: 'detached', timeout: 5000 });
  await redo.click();
  await redo.click();
  assert.equal(await page.getByLabel('Pin 1 to frame').inputValue(), String(TO));
  await solved();
  assert.deepEqual(editor.errors, []);
});

test('a share link reproduces the pin; its remove button removes it', { timeout: 300_000 }, async () => {
  await page.getByRole('button', { name: 'Share', exact: true }).click();
  const field = page.getByRole('textbox', { name: 'Share link' });
  await field.waitFor({ timeout: 180_000 });
  const link = await field.inputValue();
  const shared = await openPage(editor.browser, link, { viewport: VIEWPORT });
  const p = shared.page;
  await p.locator('.app[data-scene-state="ready"][data-result="stored"]').waitFor({ timeout: 60_000 });
  await pinRows(p).first().waitFor();
  assert.equal(await pinRows(p).count(), 1);
  assert.match(await pinRows(p).first().innerText(), /Lead LeftHand ↔ Follow RightArm/);
  assert.equal(await p.getByLabel('Pin 1 from frame').inputValue(), String(FROM));
  assert.equal(await p.getByLabel('Pin 1 to frame').inputValue(), String(TO));
  const stored = await trackError(p);
  assert.ok(stored.maxMm < PIN_TOLERANCE_MM, `the stored result holds it: ${stored.maxMm.toFixed(1)} mm`);
  // still the stored result: the shared document's pins are the ones it was solved with
  assert.equal(await p.locator('.app').getAttribute('data-result'), 'stored');
  await p.getByRole('button', { name: 'Remove pin 1' }).click();
  await pinRows(p).first().waitFor({ state: 'detached', timeout: 5000 });
  assert.deepEqual(shared.errors, []);
});

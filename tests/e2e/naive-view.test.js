// End-to-end: the demo shows the win (issue #17). Its input (one CMU pair) has no capsule
// overlap deeper than 5 mm, by the solver's report and by core/rig/measures on the bytes the
// server serves; the result beats the naive retarget on the measures; the Solved / Naive / Both
// switch shows the naive retarget (the same positions as core/solver/naive-retarget.js, whose
// contact error equals the report's naive one) and the timeline marks where naive breaks the
// interaction. Screenshots: tests/artifacts/naive-*.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer } from './helpers/server.js';
import { launchBrowser, openPage } from './helpers/browser.js';
import { saveArtifact } from './helpers/artifacts.js';
import { DEMO_SCALES } from '../../core/demo/demo-defaults.js';
import { makeScene } from '../../core/scene/scene.js';
import { buildSolverInput } from '../../core/solver/solver-input.js';
import { naiveRetarget } from '../../core/solver/naive-retarget.js';
import { contactErrorMm, penetrationMaxMm } from '../../core/rig/measures.js';
import { demoCharacters, waitSolved } from './helpers/editor.js';

let server, browser, page, input;
const metric = async (key, col) => Number(await page.locator(`tr[data-metric="${key}"] td`).nth(col).innerText());
const verdict = (key) => page.locator(`tr[data-metric="${key}"]`).getAttribute('data-verdict');

before(async () => {
  server = await startServer();
  browser = await launchBrowser();
  ({ page } = await openPage(browser, `${server.url}/`, { viewport: { width: 1366, height: 768 } }));
  await page.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 60_000 });
  // the demo as the page reads it (demo-scene.js: parseBVH each file, one scene, 30 fps solver frames)
  const characters = await demoCharacters(server.url);
  input = buildSolverInput(makeScene(characters), { fps: 30 });
  await page.locator(`[data-testid="measures"][data-scale="${DEMO_SCALES.join(',')}"]`).waitFor({ timeout: 150_000 });
  await waitSolved(page, 150_000);
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

test("the demo's input has no penetration deeper than 5 mm and the result beats naive", async (t) => {
  const js = penetrationMaxMm(input, input.positions);
  const reported = await metric('referencePenetrationMaxMm', 0);
  t.diagnostic(
    `input: deepest overlap ${reported} mm (report), ` +
      `${js.penetrationMaxMm.toFixed(1)} mm on ${js.penetrationFrames} frames (core/rig/measures)`,
  );
  assert.ok(reported <= 5, `the report's input overlap ${reported} mm`);
  assert.ok(js.penetrationMaxMm <= 5, `the served files' overlap ${js.penetrationMaxMm} mm`);
  const rows = {};
  for (const key of [
    'contactErrorMm',
    'footSlideMm',
    'footSlideMaxMm',
    'jointVelocityDiff',
    'laplacianEnergy',
    'penetrationMaxMm',
    'penetrationFrames',
    'boneErrorPct',
  ])
    rows[key] = [await metric(key, 0), await metric(key, 1)];
  t.diagnostic(
    Object.entries(rows)
      .map(([k, [r, n]]) => `${k} ${r} (naive ${n})`)
      .join('; '),
  );
  // every measure the naive retarget can lose on, it loses
  for (const key of ['contactErrorMm', 'footSlideMm', 'footSlideMaxMm', 'laplacianEnergy', 'jointVelocityDiff']) {
    assert.equal(await verdict(key), 'better', `${key}: ${rows[key][0]} vs naive ${rows[key][1]}`);
  }
  assert.ok(
    rows.contactErrorMm[0] * 3 < rows.contactErrorMm[1],
    "the grip is kept: a third of naive's contact error or less",
  );
  // no deeper overlap than naive (both none on this take)
  for (const key of ['penetrationMaxMm', 'penetrationFrames']) {
    assert.ok(rows[key][0] <= rows[key][1], `${key}: ${rows[key][0]} vs naive ${rows[key][1]}`);
  }
  // naive keeps the scaled bones exactly by construction (0 %); the solve trades a little for the contacts
  assert.ok(rows.boneErrorPct[0] < 0.5, `bone error ${rows.boneErrorPct[0]} %`);
});

// Issue #17 asks for a result better than naive on every measure, the joint velocity difference
// included: 0.0048 against naive's 0.0051 (m/s)^2 at 1.2 / 0.85 (native, default settings). It was
// 0.0055 while a planted toe base moved to its target left the toe tip at the reference, so the
// Lead's toe tips started (and, the tip held only by the Laplacian, stayed) turned 55-87 degrees;
// a plant now carries its free descendants (wasm/src/solver/problem_state.cpp).
test("the demo's joint velocity difference is below naive's", async (t) => {
  const [result, naive] = [await metric('jointVelocityDiff', 0), await metric('jointVelocityDiff', 1)];
  t.diagnostic(`jointVelocityDiff ${result} (naive ${naive}) (m/s)^2`);
  assert.equal(await verdict('jointVelocityDiff'), 'better', `jointVelocityDiff ${result} vs naive ${naive}`);
  assert.ok(result < naive, `${result} < ${naive}`);
});

test('Naive shows the naive retarget (core/solver/naive-retarget.js), measured as the report does', async (t) => {
  const solved = await page.evaluate(() => window.duetView.track());
  await page.getByTestId('compare-switch').getByText('Naive', { exact: true }).click();
  await page.locator('.app[data-compare="naive"]').waitFor();
  assert.match(await page.locator('.frame-badge').innerText(), /Naive retarget/);
  const shown = await page.evaluate(() => window.duetView.track());
  const expected = naiveRetarget(input, { scale: DEMO_SCALES, segmentScale: DEMO_SCALES.map(() => ({})) });
  assert.equal(shown.positions.length, expected.length);
  let worst = 0,
    moved = 0;
  for (let k = 0; k < expected.length; k++) {
    worst = Math.max(worst, Math.abs(shown.positions[k] - expected[k]));
    moved = Math.max(moved, Math.abs(shown.positions[k] - solved.positions[k]));
  }
  t.diagnostic(
    `naive drawn vs naive-retarget.js: ${(worst * 1000).toFixed(4)} mm; ` +
      `naive vs solved up to ${(moved * 1000).toFixed(0)} mm`,
  );
  assert.ok(worst < 1e-6, "the page draws naive-retarget.js's positions");
  assert.ok(moved > 0.05, 'and they are not the result');
  const js = contactErrorMm(input, expected).contactErrorMm;
  const reported = await metric('contactErrorMm', 1);
  t.diagnostic(`naive contact error: ${js.toFixed(2)} mm here, ${reported} mm in the solver's report`);
  assert.ok(Math.abs(js - reported) <= 0.06, 'the same naive retarget as the solver measures');
  saveArtifact('naive-only.png', await page.screenshot());

  await page.getByTestId('compare-switch').getByText('Both', { exact: true }).click();
  await page.locator('.app[data-compare="both"] .viewport[data-ghosts="2"]').waitFor({ timeout: 10_000 });
  const both = await page.evaluate(() => window.duetView.track());
  assert.deepEqual(
    both.positions.slice(0, 300),
    solved.positions.slice(0, 300),
    'Both draws the result, naive as the ghost',
  );
  assert.equal(
    await page.getByRole('checkbox', { name: 'Original motion (ghost)' }).isDisabled(),
    true,
    'the ghost shows naive meanwhile',
  );
  await page.getByRole('slider', { name: 'Timeline' }).fill('150');
  await page.locator('.viewport[data-frame="150"]').waitFor();
  await page.waitForTimeout(300);
  saveArtifact('naive-vs-solved.png', await page.screenshot());
  await page.getByTestId('compare-switch').getByText('Solved', { exact: true }).click();
  await page.locator('.app[data-compare="solved"] .viewport[data-ghosts="0"]').waitFor({ timeout: 10_000 });
});

test('the timeline marks the frames where naive breaks a contact, slides a foot or interpenetrates', async (t) => {
  const rows = await page
    .getByTestId('naive-breaks')
    .locator('[data-kind]')
    .evaluateAll((els) =>
      els.map((e) => ({
        kind: e.dataset.kind,
        frames: e.dataset.frames ? e.dataset.frames.split(',').map(Number) : [],
        result: Number(e.dataset.resultFrames),
        runs: e.querySelectorAll('.break-run').length,
        title: e.title,
      })),
    );
  t.diagnostic(
    rows.map((r) => `${r.kind}: naive ${r.frames.length} frames in ${r.runs} runs, result ${r.result}`).join('; '),
  );
  assert.deepEqual(
    rows.map((r) => r.kind),
    ['contact', 'slide', 'overlap'],
  );
  const [contact, slide, overlap] = rows;
  assert.ok(contact.frames.length > 0 && contact.runs > 0, 'naive loses the grip somewhere');
  assert.ok(contact.result < contact.frames.length, 'the result on fewer frames');
  assert.ok(
    slide.frames.length > 0 && slide.result < slide.frames.length,
    'naive slides planted feet; the result less',
  );
  assert.equal(
    overlap.frames.length,
    await metric('penetrationFrames', 1),
    "overlap marks = the report's naive frames",
  );
  assert.match(contact.title, /Naive breaks a contact on \d+ frames/);
  // the marks sit at their frames: clicking the middle of the first contact run seeks into it
  const box = await page.getByTestId('naive-breaks').locator('[data-kind="contact"]').boundingBox();
  const [first] = contact.frames;
  let last = first;
  while (contact.frames.includes(last + 1)) last++;
  const mid = (first + last) / 2,
    frames = input.frames - 1;
  await page.mouse.click(box.x + box.width * (mid / frames), box.y + box.height / 2);
  const at = Number(await page.locator('.viewport').getAttribute('data-frame'));
  assert.ok(Math.abs(at - mid) <= Math.max(2, (last - first) / 2 + 1), `clicked at frame ${mid}, now at ${at}`);
});

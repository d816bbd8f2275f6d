// End-to-end: the first playable page. Starts the real server on the built app, opens it in
// Chromium (software WebGL) and checks isolation, the WASM solver, drawing, playback, the
// timeline and the interaction-mesh overlay. Screenshots go to tests/artifacts/.
// Run: npx vite build --config web/vite.config.js && node --test tests/e2e/
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer } from './helpers/server.js';
import { launchBrowser, openPage } from './helpers/browser.js';
import { createPixelProbe } from './helpers/pixels.js';
import { saveArtifact } from './helpers/artifacts.js';

let server, browser, probe, page, errors;
const canvas = () => page.locator('canvas.viewport-canvas');
const shot = () => canvas().screenshot();
const viewport = () => page.locator('.viewport');

before(async () => {
  server = await startServer();
  browser = await launchBrowser();
  probe = await createPixelProbe(browser);
  ({ page, errors } = await openPage(browser, `${server.url}/`));
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

test('the page is cross-origin isolated', async () => {
  assert.equal(await page.evaluate(() => window.crossOriginIsolated), true);
  await assert.doesNotReject(page.locator('.status-line[data-isolated="true"]').waitFor({ timeout: 5000 }));
  // the engine's state is in About (the header only shows what needs attention)
  assert.doesNotMatch(await page.locator('.status-line').innerText(), /isolated/);
  assert.match(await page.getByTestId('engine-status').innerText(), /Cross-origin isolated/);
});

test('the WASM module loads in its worker and reports a version and threads', async () => {
  const status = page.locator('.status-line');
  await page.waitForFunction(
    () => {
      const s = document.querySelector('.status-line')?.dataset.solverState;
      return s === 'ready' || s === 'error';
    },
    null,
    { timeout: 60_000 },
  );
  assert.equal(await status.getAttribute('data-solver-state'), 'ready', `solver failed: ${await status.innerText()}`);
  await page.getByRole('button', { name: 'About' }).click();
  const about = page.getByTestId('about');
  await about.waitFor();
  const text = await page.getByTestId('engine-status').innerText();
  await about.getByRole('button', { name: 'Close' }).click();
  await about.waitFor({ state: 'hidden' });
  const version = await status.getAttribute('data-solver-version');
  const threads = Number(await status.getAttribute('data-solver-threads'));
  assert.ok(version && version.length > 0, 'a module version is shown');
  assert.ok(threads >= 1, `thread count ${threads}`);
  const shown = version.replace(/\s*\(.*$/, ''); // the status line shows the part before " (...)"
  assert.ok(shown.length > 0 && text.includes(shown), `About "${text}" shows the version "${shown}"`);
  assert.match(text, new RegExp(`${threads} threads?`));
});

test('the demo scene loads and both characters are drawn in their colours', async (t) => {
  await page.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 60_000 });
  // the figures are drawn once the scene's motion is in the viewer, a render after "ready"
  await page.locator('.viewport:not([data-characters="0"])').waitFor({ timeout: 10_000 });
  const count = Number(await viewport().getAttribute('data-characters'));
  assert.ok(count >= 2, `characters drawn: ${count}`);
  const colors = await page.locator('.character-list .swatch').evaluateAll((els) =>
    els.map(
      (e) =>
        `#${getComputedStyle(e)
          .backgroundColor.match(/\d+/g)
          .slice(0, 3)
          .map((v) => Number(v).toString(16).padStart(2, '0'))
          .join('')}`,
    ),
  );
  assert.equal(colors.length, count);
  await page.waitForTimeout(300);
  const png = await shot();
  const stats = await probe.stats(png, { colors });
  t.diagnostic(
    `foreground ${stats.foregroundFraction.toFixed(3)}, ${stats.distinctColors} colours, ` +
      `per character ${stats.colorFractions.map((f) => f.toFixed(3))}`,
  );
  assert.ok(stats.foregroundFraction > 0.05, `canvas is not blank (foreground ${stats.foregroundFraction})`);
  assert.ok(stats.distinctColors > 50, `shaded, not flat (${stats.distinctColors} colours)`);
  stats.colorFractions.forEach((f, i) =>
    assert.ok(f > 0.002, `character ${i} (${colors[i]}) covers ${f} of the canvas`),
  );
  saveArtifact('foundation-paused.png', await page.screenshot());
});

test('Play advances the timeline and changes the picture; Pause stops it', async (t) => {
  const timeline = page.getByRole('slider', { name: 'Timeline' });
  const before0 = Number(await timeline.inputValue());
  await page.getByRole('button', { name: 'Play', exact: true }).click();
  await page.getByRole('button', { name: 'Pause', exact: true }).waitFor({ timeout: 5000 });
  await page.waitForTimeout(300);
  const a = await shot();
  await page.waitForTimeout(1000);
  const b = await shot();
  const diff = await probe.diff(a, b);
  t.diagnostic(`changed while playing: ${diff.fraction.toFixed(4)}`);
  assert.ok(diff.fraction > 0.002, `picture changes while playing (${diff.fraction} of pixels)`);
  const playing = Number(await timeline.inputValue());
  assert.ok(playing !== before0, `timeline moved from ${before0} (now ${playing})`);
  // the frame counter is a typed field ("Frame"): its value is the frame shown
  assert.match(await page.getByRole('textbox', { name: 'Frame', exact: true }).inputValue(), /^\d+$/);

  await page.getByRole('button', { name: 'Pause', exact: true }).click();
  await page.getByRole('button', { name: 'Play', exact: true }).waitFor({ timeout: 5000 });
  const stopped = Number(await timeline.inputValue());
  await page.waitForTimeout(400);
  assert.equal(Number(await timeline.inputValue()), stopped, 'paused timeline stays put');
});

test('the timeline scrubs to a frame and shows its number and time', async () => {
  const timeline = page.getByRole('slider', { name: 'Timeline' });
  const max = Number(await timeline.getAttribute('max'));
  assert.ok(max > 10, `timeline has frames (max ${max})`);
  const target = Math.floor(max / 2);
  const a = await shot();
  await timeline.fill(String(target));
  await page.locator(`.viewport[data-frame="${target}"]`).waitFor({ timeout: 5000 });
  const fps = Number((await page.locator('.facts').innerText()).match(/([\d.]+) fps/)[1]);
  assert.equal(await page.getByRole('textbox', { name: 'Frame', exact: true }).inputValue(), String(target));
  const seconds = (target / fps).toFixed(2);
  assert.ok((await page.getByTestId('time-readout').innerText()).includes(`${seconds} s`), `time ${seconds} s shown`);
  await page.waitForTimeout(200);
  const diff = await probe.diff(a, await shot());
  assert.ok(diff.fraction > 0.002, `scrubbing redraws the pose (${diff.fraction})`);
});

test('"Interaction mesh" overlays the mesh edges computed by the solver', async (t) => {
  const status = page.locator('.status-line');
  assert.equal(
    await status.getAttribute('data-solver-state'),
    'ready',
    `needs the solver: ${await status.innerText()}`,
  );
  assert.equal(await viewport().getAttribute('data-mesh-edges'), '0');
  const a = await shot();
  const toggle = page.getByRole('checkbox', { name: 'Interaction mesh' });
  await toggle.check();
  await page.waitForFunction(() => Number(document.querySelector('.viewport')?.dataset.meshEdges) > 0, null, {
    timeout: 30_000,
  });
  const edges = Number(await viewport().getAttribute('data-mesh-edges'));
  assert.ok(edges > 0, `edges drawn: ${edges}`);
  await page.waitForTimeout(200);
  const b = await shot();
  const diff = await probe.diff(a, b);
  t.diagnostic(`${edges} edges; overlay changed ${diff.fraction.toFixed(4)} of the canvas`);
  assert.ok(diff.fraction > 0.005, `the overlay changes the picture (${diff.fraction})`);
  saveArtifact('foundation.png', await page.screenshot());

  await toggle.uncheck();
  await page.locator('.viewport[data-mesh-edges="0"]').waitFor({ timeout: 5000 });
});

test('no page errors or failed requests', () => {
  assert.deepEqual(errors, []);
});

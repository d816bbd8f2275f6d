// End-to-end: posture edits in the view (issue #17). On the demo (one CMU pair, solved at the
// demo's scales): the pointer over a joint highlights it, shows its name and changes the
// cursor; while a hand is dragged (pointer down, several moves, before the release) the drawn
// hand follows the pointer and the arm bends with it (the IK preview, bone lengths kept);
// after the release the edit re-solves and the view shows the solved result, not the preview.
// Screenshots: tests/artifacts/posture-*.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer } from './helpers/server.js';
import { launchBrowser, openPage } from './helpers/browser.js';
import { saveArtifact } from './helpers/artifacts.js';
import { parseBVH } from '../../core/formats/bvh.js';
import { recordCanvasSizes, waitSolved } from './helpers/editor.js';

let server, browser, page, joints, errors;
const FRAME = 60;
const canvas = () => page.locator('canvas.viewport-canvas');
const viewport = () => page.locator('.viewport');
const project = (c, j) => page.evaluate(([c, j]) => window.duetView.projectJoint(c, j), [c, j]);
const position = (c, j) => page.evaluate(([c, j]) => window.duetView.jointPosition(c, j), [c, j]);
const dist = (a, b) => Math.hypot(...a.map((v, k) => v - b[k]));

const solved = (timeout = 150_000) => waitSolved(page, timeout);

before(async () => {
  server = await startServer();
  browser = await launchBrowser();
  ({ page, errors } = await openPage(browser, `${server.url}/`, { viewport: { width: 1366, height: 768 } }));
  await page.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 60_000 });
  const manifest = await (await fetch(`${server.url}/demo/scene.json`)).json();
  const text = await (await fetch(`${server.url}/demo/${manifest.files[0]}`)).text();
  joints = parseBVH(text, { file: manifest.files[0] }).joints;
  await solved();
  await page.getByRole('slider', { name: 'Timeline' }).fill(String(FRAME));
  await page.locator(`.viewport[data-frame="${FRAME}"]`).waitFor();
  await page.waitForTimeout(200);
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

test('the pointer over a joint highlights it, names it and changes the cursor', async () => {
  const hand = joints.findIndex((j) => j.name === 'LeftHand');
  const box = await canvas().boundingBox();
  await page.mouse.move(box.x + 5, box.y + 5);
  assert.equal(await viewport().getAttribute('data-hover'), '');
  assert.equal(await canvas().evaluate((c) => getComputedStyle(c).cursor), 'auto');
  const p = await project(0, hand);
  await page.mouse.move(box.x + p.x, box.y + p.y);
  const [c, j] = (await viewport().getAttribute('data-hover')).split(':').map(Number);
  // the joint drawn nearest the pointer: the hand (CMU's finger base and thumb sit on it, 0 mm away)
  assert.equal(c, 0, `hovering character ${c}`);
  assert.ok(dist(Object.values(await project(c, j)), [p.x, p.y]) < 1, `${joints[j].name} is under the pointer`);
  const label = page.getByTestId('joint-hover');
  assert.equal(await label.innerText(), joints[j].name);
  assert.equal(joints[j].name, 'LeftHand');
  assert.equal(await canvas().evaluate((e) => getComputedStyle(e).cursor), 'pointer');
  saveArtifact('posture-hover.png', await page.screenshot());
  await page.mouse.move(box.x + 5, box.y + 5);
  await label.waitFor({ state: 'detached', timeout: 2000 });
  assert.equal(await canvas().evaluate((e) => getComputedStyle(e).cursor), 'auto');
});

test('while a hand is dragged the arm follows the pointer; after the release the solve is shown', async (t) => {
  const hand = joints.findIndex((j) => j.name === 'LeftHand');
  const elbow = joints[hand].parent;
  const box = await canvas().boundingBox();
  const p = await project(0, hand);
  const x = box.x + p.x,
    y = box.y + p.y;
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.up();
  await page.locator(`.viewport[data-selection="0:${hand}"]`).waitFor({ timeout: 5000 });
  await page.waitForTimeout(150);
  const start = await position(0, hand);
  const startElbow = await position(0, elbow);
  const upper = dist(startElbow.shown, start.shown);

  await page.mouse.move(x + 1, y + 1);
  await page.mouse.move(x, y);
  await page.mouse.down();
  const steps = 8;
  for (let k = 1; k <= steps; k++) {
    await page.mouse.move(x + 3 * k, y - 5 * k);
    await page.waitForTimeout(30);
    const s = await project(0, hand);
    const off = Math.hypot(box.x + s.x - (x + 3 * k), box.y + s.y - (y - 5 * k));
    assert.ok(off < 6, `move ${k}: the drawn hand is ${off.toFixed(1)} px from the pointer`);
  }
  const during = await position(0, hand);
  const duringElbow = await position(0, elbow);
  t.diagnostic(
    `before release: hand moved ${(1000 * dist(during.shown, start.shown)).toFixed(0)} mm, ` +
      `elbow ${(1000 * dist(duringElbow.shown, startElbow.shown)).toFixed(0)} mm, forearm ` +
      `${(1000 * upper).toFixed(1)} -> ${(1000 * dist(duringElbow.shown, during.shown)).toFixed(1)} mm`,
  );
  assert.ok(dist(during.shown, start.shown) > 0.02, 'the drawn hand moved with the pointer');
  assert.ok(dist(during.motion, start.motion) < 1e-9, 'not yet solved: the result is as before');
  assert.ok(dist(duringElbow.shown, startElbow.shown) > 0.002, 'the elbow follows the hand');
  assert.ok(Math.abs(dist(duringElbow.shown, during.shown) - upper) < 0.002, 'the forearm keeps its length');
  assert.equal(await page.locator('.edit-list li').count(), 0, 'no edit before the release');
  saveArtifact('posture-dragging.png', await page.screenshot());
  await page.mouse.up();

  await page.locator('.edit-list li').first().waitFor({ timeout: 5000 });
  const target = during.shown;
  await page.waitForFunction(() => document.querySelector('.app')?.dataset.solvePhase === 'solving', null, {
    timeout: 10_000,
    polling: 20,
  });
  await solved();
  // the last run's break rows stay under the view until the new run's are made (stale meanwhile)
  assert.equal(await page.getByTestId('naive-breaks').count(), 1, 'the break rows kept their place');
  await page.locator('[data-testid="naive-breaks"]:not([data-stale])').waitFor({ timeout: 10_000 });
  await page.waitForTimeout(200);
  const after = await position(0, hand);
  t.diagnostic(
    `solved: the hand ${(1000 * dist(after.motion, target)).toFixed(0)} mm from the dragged point, ` +
      `${(1000 * dist(start.motion, target)).toFixed(0)} mm before the edit`,
  );
  assert.ok(dist(after.shown, after.motion) < 1e-9, 'the view shows the solved result, not the preview');
  assert.ok(dist(after.motion, target) < dist(start.motion, target) / 2, 'the solve moved the hand to the edit');
  saveArtifact('posture-solved.png', await page.screenshot());
  assert.deepEqual(errors, []);
});

// Issue #14, part 2: 50 drags of one hand in pairs, the second of each pair started as soon as
// the first is released (its solve then still runs and must be dropped, not shown): after each
// pair, once solved, the view shows the solved result and it is the pair's last drag's solve,
// not the first's. The two drags of a pair go opposite ways (a zigzag of 40 px), so a stale
// result would lie nearer the other target.
test('50 drags of a hand: every final position is the one solved and shown, no stale result wins', async (t) => {
  const hand = joints.findIndex((j) => j.name === 'LeftHand');
  const box = await canvas().boundingBox();
  const p0 = await project(0, hand);
  // a click on the hand as drawn now, again while a result moving it lands between the
  // projection and the click (the click then picks nothing)
  const select = async () => {
    for (let attempt = 0; attempt < 5; attempt++) {
      const p = await project(0, hand);
      await page.mouse.move(box.x + p.x, box.y + p.y);
      await page.mouse.down();
      await page.mouse.up();
      try {
        await page.locator(`.viewport[data-selection="0:${hand}"]`).waitFor({ timeout: 2000 });
        return;
      } catch {
        // the click picked nothing: project again
      }
    }
    throw new Error('the hand could not be selected in five clicks');
  };
  await select();
  const missed = {}; // presses retried, by the handle they took (none: 'null')
  // Presses the centre of the hand's gizmo (its free move) where it is drawn now. A result of the
  // running solve can move the gizmo between the projection and the press, which then misses it
  // or takes one of its axes: that press is let go unmoved, the hand selected again and the press
  // retried, so every drag counted is a free drag to its target.
  const grab = async () => {
    for (let attempt = 0; attempt < 5; attempt++) {
      const p = await project(0, hand);
      const x = box.x + p.x,
        y = box.y + p.y;
      await page.mouse.move(x, y);
      await page.mouse.down();
      const axis = await page.evaluate(() => window.duetView.info().dragAxis);
      if (axis === 'XYZ') return { x, y };
      await page.mouse.up();
      missed[axis] = (missed[axis] ?? 0) + 1;
      await select();
    }
    throw new Error('the hand could not be grabbed in five presses');
  };
  // from the hand as drawn now to the canvas point (ex, ey): the two drags of a pair end 80 px
  // apart whether the second starts from the first's preview, its solve or the result before it
  const dragTo = async (ex, ey) => {
    const { x, y } = await grab();
    for (let k = 1; k <= 4; k++) await page.mouse.move(x + ((box.x + ex - x) * k) / 4, y + ((box.y + ey - y) * k) / 4);
    const target = (await position(0, hand)).shown; // the drawn hand at the release: the edit's target
    await page.mouse.up();
    return target;
  };
  // every size the canvas takes during the drags: the timeline's rows under it keep their place
  // while each re-solve runs, so the view does not jump (and the hand stays under the pointer)
  const canvasSizes = await recordCanvasSizes(page);
  const solves0 = Number(await page.locator('.app').getAttribute('data-solves'));
  let worst = 0;
  for (let pair = 0; pair < 25; pair++) {
    const s = pair % 2 ? 1 : -1;
    // about the hand's first place on screen: a solved hand lands a few mm off its target, and
    // pairs that started where the last one ended walked the hand off the canvas
    const first = await dragTo(p0.x + 40 * s, p0.y - 10);
    const last = await dragTo(p0.x - 40 * s, p0.y + 10);
    await solved();
    const shown = await position(0, hand);
    assert.ok(dist(shown.shown, shown.motion) < 1e-9, `pair ${pair}: the view shows the solved result`);
    const toLast = dist(shown.motion, last),
      toFirst = dist(shown.motion, first);
    assert.ok(dist(first, last) > 0.05, `pair ${pair}: the two targets lie apart`);
    assert.ok(toLast < toFirst, `pair ${pair}: the solved hand is the last drag's (${toLast} m vs ${toFirst} m)`);
    worst = Math.max(worst, toLast / toFirst);
  }
  const solves = Number(await page.locator('.app').getAttribute('data-solves')) - solves0;
  t.diagnostic(
    `${solves} solves asked for 50 drags (presses retried: ${JSON.stringify(missed)}); ` +
      `solved hand / other target distance ratio at most ${worst}`,
  );
  const sizes = await canvasSizes();
  assert.equal(sizes.length, 1, `the view kept one size through 50 re-solves (${sizes.join(', ')})`);
  assert.equal(await page.locator('.edit-list li').count(), 1, 'one edit, moved by every drag');
  assert.deepEqual(errors, []);
});

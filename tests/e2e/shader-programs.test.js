// End-to-end: three's shader programs are linked before anything is drawn with them (issue 14, the UI
// never blocks: web/src/viewer/program-warmup.js and shared-materials.js). A program's first draw
// waits for its link, under SwiftShader 0.1-2 s for the capsules' (bench/README.md, "Shader
// programs"). Once the demo is drawn and the page idle, switching every layer on links no program;
// opening a take draws its characters with the programs the demo linked (none freed with the demo's
// figures and linked again), and whatever else it needs was linked by the warm-up, not by a draw.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { closeEditor, openEditor, waitSolved } from './helpers/editor.js';
import { cmuTakes } from '../data-dir.js';

let editor, page;
const take = cmuTakes().find((t) => t[0].includes('22_07')) ?? cmuTakes()[0];
const shaders = () => page.evaluate(() => window.duetView.shaders());
const LAYERS = [
  'Original motion (ghost)',
  'Interaction mesh',
  'Planted feet',
  'Collision capsules',
  'Centre of gravity and support',
];

/** Until the warm-up has nothing left to do. */
async function settled() {
  const idle = () => {
    const s = window.duetView.shaders();
    return !s.scheduled && s.held === 0;
  };
  await page.waitForFunction(idle, null, { timeout: 30_000, polling: 100 });
}

/** Moves the playhead by a frame: a frame is drawn. */
async function step() {
  const timeline = page.getByRole('slider', { name: 'Timeline' });
  const at = Number(await timeline.inputValue());
  await timeline.fill(String(at === 10 ? 11 : 10));
}

/** Until the view has drawn a frame after `act()`. */
async function drawn(act = step) {
  const n = await page.evaluate(() => window.duetView.renders());
  await act();
  await page.waitForFunction((k) => window.duetView.renders() > k, n, { timeout: 30_000, polling: 50 });
}

before(async () => {
  editor = await openEditor();
  ({ page } = editor);
  await waitSolved(page, 150_000);
  await settled();
  await drawn(); // the demo's characters drawn (their shadow pass links its program on its first draw)
});

after(() => closeEditor(editor));

/** The programs in use now that `start` did not have, and how many of them the warm-up linked. */
async function since(start) {
  const now = await shaders();
  return { made: now.programs.filter((p) => !start.programs.includes(p)), linked: now.linked - start.linked };
}

test('every layer switched on draws with programs linked before its first draw', async (t) => {
  const start = await shaders();
  t.diagnostic(`after the demo: ${start.programs.length} programs, ${start.linked} linked by the warm-up`);
  const show = [
    ...LAYERS.map((name) => [name, () => page.getByRole('checkbox', { name }).check()]),
    ['Both', () => page.locator('.compare-switch label', { hasText: 'Both' }).click()],
  ];
  for (const [name, act] of show) {
    await drawn(act);
    const { made, linked } = await since(start);
    assert.equal(made.length, linked, `"${name}" linked a program when drawn: ${made.join(', ')}`);
  }
  t.diagnostic(`new with the layers: ${(await since(start)).made.join(', ') || 'none'}`);
  await page.locator('.compare-switch label', { hasText: 'Solved' }).click();
  for (const name of LAYERS) await page.getByRole('checkbox', { name }).uncheck();
});

test("a take's characters are drawn with the programs the demo linked", { timeout: 180_000 }, async (t) => {
  const start = await shaders();
  await page.getByLabel('Open clips').setInputFiles(take);
  await page.locator('.scene-title', { hasText: path.basename(take[1]) }).waitFor({ timeout: 30_000 });
  await page.locator('.viewport[data-characters="2"]').waitFor();
  // the take's own run (a user's clips open at scale 1), not the demo's
  await page.locator('[data-testid="measures"][data-scale="1,1"][data-stale="false"]').waitFor({ timeout: 150_000 });
  await waitSolved(page, 150_000);
  await settled();
  await drawn();
  const end = await shaders();
  const { made, linked } = await since(start);
  t.diagnostic(`new with the take: ${made.join(', ') || 'none'}, ${linked} linked by the warm-up`);
  const freed = start.programs.filter((p) => !end.programs.includes(p));
  assert.deepEqual(freed, [], 'programs of the demo freed (and linked again for the take)');
  assert.equal(made.length, linked, `a program was linked by a draw: ${made.join(', ')}`);
});

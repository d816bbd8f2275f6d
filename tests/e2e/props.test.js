// End-to-end: props (issue 18). The real server and Chromium on the demo scene: "Add prop" with a
// moving box (a GLB the project's own writer makes, animated beside the dancers) puts it in the
// characters panel, its points join the solver's vertices, the solve finishes, the box is drawn
// in the viewport (and moves between frames); Export glTF holds its node and its motion, Export
// BVH writes its one-root BVH; marking it fixed re-solves; Remove takes it out again.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { closeEditor, downloadsOf, openEditor, parseGLB, waitSolved } from './helpers/editor.js';
import { saveArtifact } from './helpers/artifacts.js';
import { boxFile } from './helpers/prop-box.js';
import { MESH_SAMPLE_POINTS } from '../../core/scene/prop-shape.js';
import { readPropFile } from '../../core/formats/prop-file.js';

let editor, page, errors;
const view = () => page.locator('.viewport').evaluate((e) => ({ ...e.dataset }));
const solves = () => page.locator('.app').evaluate((e) => Number(e.dataset.solves));
const solved = (timeout = 120_000) => waitSolved(page, timeout);

before(async () => {
  editor = await openEditor();
  ({ page, errors } = editor);
});
after(() => closeEditor(editor));

test('Add prop: the box joins the scene, is solved, drawn, and exported', { timeout: 300_000 }, async () => {
  await solved();
  const before0 = await page.evaluate(() => window.duetView.track().vertices);
  assert.equal((await view()).props, '0');
  const n0 = await solves();
  await page.getByTestId('prop-file').setInputFiles(boxFile());
  await page.getByTestId('prop-card').waitFor({ timeout: 20_000 });
  await page.waitForFunction((n) => Number(document.querySelector('.app')?.dataset.solves) > n, n0, {
    timeout: 60_000,
  });
  await solved();
  assert.equal((await view()).props, '1', 'the box is drawn');
  const track = await page.evaluate(() => window.duetView.track());
  assert.equal(
    track.vertices,
    before0 + MESH_SAMPLE_POINTS,
    `its ${MESH_SAMPLE_POINTS} sample points are solver vertices`,
  );
  // the drawn box moves: its first point at two frames
  const at = (f) => track.positions.slice((f * track.vertices + before0) * 3, (f * track.vertices + before0) * 3 + 3);
  const a = at(0),
    b = at(30);
  assert.ok(Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) > 0.01, 'the box moves');
  saveArtifact('props-box.png', await page.screenshot());

  const [glb] = await downloadsOf(page, 'Export glTF', 1);
  const gltf = await parseGLB(fs.readFileSync(await glb.path()));
  const node = gltf.scene.getObjectByName('prop-box');
  assert.ok(node?.isMesh, 'the glTF has the box node');
  const tracks = gltf.animations[0].tracks.map((t) => t.name);
  assert.ok(
    tracks.includes('prop-box.position') && tracks.includes('prop-box.quaternion'),
    tracks.filter((t) => t.startsWith('prop')).join(),
  );

  const bvhs = await downloadsOf(page, 'Export BVH', 3);
  const names = bvhs.map((d) => d.suggestedFilename()).sort();
  assert.ok(names.includes('box_retargeted.bvh'), names.join());
  const boxBvh = bvhs.find((d) => d.suggestedFilename() === 'box_retargeted.bvh');
  const back = readPropFile(fs.readFileSync(await boxBvh.path()), 'box.bvh');
  assert.ok(back.frameCount > 100, `the box's BVH has its motion (${back.frameCount} frames)`);

  // fixed: a new solve; removed: back to the dancers alone
  const n1 = await solves();
  await page.getByLabel('box kind').selectOption('fixed');
  await page.waitForFunction((n) => Number(document.querySelector('.app')?.dataset.solves) > n, n1, {
    timeout: 60_000,
  });
  await solved();
  await page.getByTestId('prop-card').getByRole('button', { name: 'Remove' }).click();
  await page.waitForFunction(() => document.querySelector('.viewport')?.dataset.props === '0', null, {
    timeout: 20_000,
  });
  assert.deepEqual(errors, [], 'no page errors');
});

test(
  'FBX props: a bad one says why and leaves the scene as it was; the Blender crate joins it',
  { timeout: 180_000 },
  async () => {
    const fixtures = new URL('../fixtures/props/', import.meta.url).pathname;
    await solved();
    const before = await page.evaluate(() => window.duetView.track().vertices);
    const cards = await page.getByTestId('prop-card').count();
    const n0 = await solves();
    await page.getByTestId('prop-file').setInputFiles(`${fixtures}no-mesh.fbx`);
    const msg = page.getByTestId('message');
    await msg.filter({ hasText: 'no-mesh.fbx' }).waitFor({ timeout: 20_000 });
    assert.match(await msg.innerText(), /Could not add the prop: no-mesh\.fbx: has no mesh to use as a prop/);
    assert.equal(await page.getByTestId('prop-card').count(), cards, 'no prop added');
    await page.waitForTimeout(1500); // longer than the re-solve debounce
    assert.equal(await solves(), n0, 'nothing re-solved');
    assert.equal(await page.evaluate(() => window.duetView.track().vertices), before, 'the scene as it was');
    assert.equal(await page.locator('.app').evaluate((e) => e.dataset.sceneState), 'ready');

    await page.getByTestId('prop-file').setInputFiles(`${fixtures}crate.fbx`);
    await page.getByTestId('prop-card').nth(cards).waitFor({ timeout: 20_000 });
    assert.equal(await page.getByLabel('crate kind').inputValue(), 'moving', 'an animated FBX node is a moving prop');
    await page.waitForFunction((n) => Number(document.querySelector('.app')?.dataset.solves) > n, n0, {
      timeout: 60_000,
    });
    await solved();
    assert.equal(await page.evaluate(() => window.duetView.track().vertices), before + MESH_SAMPLE_POINTS);
    assert.deepEqual(errors, [], 'no page errors');
  },
);

// End-to-end: the performers' own characters (issue #11). The real server and Chromium on the
// demo scene: a target rig per performer (the mannequin A-pose GLB for Lead, the mixamo FBX for
// Follow) through the characters panel, the automatic mapping and the rest-pose ghosts; one
// mapping entry changed by hand reaches the solver (a bone's length target changes) and back;
// the solve plays as the skinned meshes (pixels change between frames in the mesh's screen
// area), the capsules and the naive copy one click away; Export glTF gives a GLB per character
// that three's GLTFLoader reads in Node with the rig's joints, skin and an animation; Export
// BVH is in the rig's hierarchy; a share link carries the rigs and the mapping. Bad files and a
// phone-sized panel: targets-files.test.js. Screenshots go to tests/artifacts/targets-*.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { openPage } from './helpers/browser.js';
import { closeEditor, downloadsOf, openEditor, parseGLB, waitSolved } from './helpers/editor.js';
import { saveArtifact } from './helpers/artifacts.js';
import { repoRoot } from '../data-dir.js';
import { parseBVH } from '../../core/formats/bvh.js';

const RIGS = path.join(repoRoot, 'tests/fixtures/rigs');
const rigFile = (name) => path.join(RIGS, name);
let editor, server, browser, probe, page, errors;
const view = () => page.locator('.viewport').evaluate((e) => ({ ...e.dataset }));
const appData = () => page.locator('.app').evaluate((e) => ({ ...e.dataset }));
const targetCard = (name) => page.getByTestId(`target-${name}`);
const lengthScales = (c) => page.evaluate((i) => window.duetSolveInput.lengthScales(i), c);
const scaleOf = (list, joint) => list.find((b) => b.name === joint)?.lengthScale;
const solved = (timeout = 120_000) => waitSolved(page, timeout);
async function loadTarget(name, file) {
  await page.getByLabel(`${name} target character`).setInputFiles(rigFile(file));
  await page.locator(`[data-testid="target-${name}"][data-target="${file}"]`).waitFor({ timeout: 60_000 });
}
/** A screenshot of the page clipped to a rectangle of the canvas (CSS pixels). */
async function canvasClip(box) {
  const c = await page.locator('canvas.viewport-canvas').boundingBox();
  const x = Math.max(0, Math.floor(box.x)),
    y = Math.max(0, Math.floor(box.y));
  const width = Math.min(c.width - x, Math.ceil(box.width)),
    height = Math.min(c.height - y, Math.ceil(box.height));
  return page.screenshot({ clip: { x: c.x + x, y: c.y + y, width, height } });
}
const union = (a, b) => {
  const x = Math.min(a.x, b.x),
    y = Math.min(a.y, b.y);
  const x1 = Math.max(a.x + a.width, b.x + b.width),
    y1 = Math.max(a.y + a.height, b.y + b.height);
  return { x, y, width: x1 - x, height: y1 - y };
};
/** Waits until the viewport's data-<key> reads `value`. */
const viewIs = (key, value, timeout = 20_000, p = page) =>
  p.waitForFunction(([k, v]) => document.querySelector('.viewport')?.dataset[k] === v, [key, value], { timeout });
/** Waits until the length target of Lead's LeftForeArm bone is (or is no longer, `changed`) `a`. */
const foreArm = (changed, a) =>
  page.waitForFunction(
    ([away, x]) => {
      const b = window.duetSolveInput.lengthScales(0)?.find((e) => e.name === 'LeftForeArm');
      return b && (away ? Math.abs(b.lengthScale - x) > 1e-3 : Math.abs(b.lengthScale - x) < 1e-9);
    },
    [changed, a],
    { timeout: 20_000 },
  );

before(async () => {
  editor = await openEditor({ pixels: true });
  ({ server, browser, probe, page, errors } = editor);
});

after(() => closeEditor(editor));

test(
  'a target rig per performer: GLB and FBX, mapped automatically, rest poses drawn over the capture',
  {
    timeout: 180_000,
  },
  async (t) => {
    await solved();
    assert.equal(await targetCard('Lead').getAttribute('data-target'), '', 'scaled copy by default');
    const before0 = await lengthScales(0);
    assert.ok(before0.length > 20 && before0.every((b) => b.lengthScale === 1), 'no length targets for a scaled copy');
    await loadTarget('Lead', 'mannequin.glb');
    await loadTarget('Follow', 'mixamo.fbx');
    // the capsules with the targets' rest poses over them (the view for checking the mapping)
    await page.getByRole('checkbox', { name: 'Target characters' }).uncheck();
    await viewIs('targetGhosts', '2');
    assert.equal((await view()).highlight, '2', 'the mapped chains are coloured on both capture figures');
    await page.waitForFunction(
      () => (window.duetSolveInput.lengthScales(0) ?? []).some((b) => Math.abs(b.lengthScale - 1) > 0.01),
      null,
      { timeout: 20_000 },
    );
    const lead = await lengthScales(0),
      follow = await lengthScales(1);
    const fmt = (list) => scaleOf(list, 'LeftForeArm').toFixed(3);
    t.diagnostic(`LeftForeArm length targets: Lead x${fmt(lead)}, Follow x${fmt(follow)}`);
    assert.ok(
      follow.some((b) => Math.abs(b.lengthScale - 1) > 0.01),
      'the FBX rig gives length targets too',
    );
    await targetCard('Lead').getByText('Joint mapping').click();
    const table = page.getByTestId('mapping-Lead');
    await table.waitFor();
    assert.equal(await table.getAttribute('data-valid'), 'true');
    assert.equal(await table.locator('tr[data-joint="pelvis"]').getAttribute('data-source'), 'Hips');
    assert.equal(await table.locator('tr[data-joint="lowerarm_l"]').getAttribute('data-source'), 'LeftForeArm');
    const twist = table.locator('tr[data-joint="lowerarm_twist_01_l"]');
    assert.equal(await twist.getAttribute('data-source'), '', 'twist bones follow their parent');
    saveArtifact('targets-loaded.png', await page.screenshot());
    await page.getByRole('checkbox', { name: 'Target characters' }).check();
  },
);

test(
  "one mapping entry changed by hand reaches the solve (a bone's length target), and back",
  {
    timeout: 240_000,
  },
  async (t) => {
    const table = page.getByTestId('mapping-Lead');
    await table.getByRole('searchbox').fill('lowerarm_l');
    assert.equal(await table.locator('tbody tr').count(), 1, 'the search keeps the one row');
    const auto = scaleOf(await lengthScales(0), 'LeftForeArm');
    const solves = Number((await appData()).solves);
    await page.getByLabel('Lead lowerarm_l source').selectOption('');
    const row = table.locator('tr[data-joint="lowerarm_l"]');
    assert.equal(await row.getAttribute('data-edited'), 'true');
    assert.equal(await row.getAttribute('data-source'), '');
    await foreArm(true, auto);
    const edited = scaleOf(await lengthScales(0), 'LeftForeArm');
    t.diagnostic(`LeftForeArm length target x${auto.toFixed(4)} -> x${edited.toFixed(4)} (elbow to hand unmapped)`);
    await solved(150_000);
    assert.ok(Number((await appData()).solves) > solves, 'the edit started a new solve');
    saveArtifact('targets-mapping-edited.png', await page.screenshot());
    // corrected back by hand: the automatic target again
    const before = Number((await appData()).solves);
    await page.getByLabel('Lead lowerarm_l source').selectOption('LeftForeArm');
    assert.equal(await row.getAttribute('data-edited'), 'false');
    await foreArm(false, auto);
    await table.getByRole('searchbox').fill('');
    // the re-solve starts after the settings debounce: "done" before it is the edited solve's
    await page.waitForFunction((n) => Number(document.querySelector('.app').dataset.solves) > n, before, {
      timeout: 30_000,
    });
    await solved(150_000);
  },
);

test(
  'the solve plays as the skinned meshes; capsules and the naive copy one click away',
  {
    timeout: 180_000,
  },
  async (t) => {
    await solved(150_000);
    await viewIs('skinned', '2', 60_000);
    assert.equal((await view()).targets, '2');
    const boxAt = async (frame) => {
      await page.getByRole('slider', { name: 'Timeline', exact: true }).fill(String(frame));
      await page.locator(`.viewport[data-frame="${frame}"]`).waitFor({ timeout: 10_000 });
      await page.waitForTimeout(200);
      return page.evaluate(() => window.duetView.targetBox(0));
    };
    const b1 = await boxAt(30),
      b2 = await boxAt(150);
    assert.ok(b1 && b1.width > 20 && b1.height > 40, `the mesh is on screen: ${JSON.stringify(b1)}`);
    const area = union(b1, b2);
    await boxAt(30);
    const a = await canvasClip(area);
    await boxAt(150);
    const b = await canvasClip(area);
    const d = await probe.diff(a, b);
    const size = `${Math.round(area.width)}x${Math.round(area.height)} px`;
    t.diagnostic(`Lead's mesh area ${size}: ${(100 * d.fraction).toFixed(1)} % of its pixels change, frame 30 to 150`);
    assert.ok(d.fraction > 0.03, 'the skinned mesh moves');
    saveArtifact('targets-playing.png', await page.screenshot());
    saveArtifact('targets-mesh-area.png', b);

    await page.getByRole('checkbox', { name: 'Naive copy (rotations)' }).check();
    await page.waitForTimeout(300);
    const naive = await canvasClip(area);
    const dn = await probe.diff(b, naive);
    t.diagnostic(`naive rotation copy vs solved at frame 150: ${(100 * dn.fraction).toFixed(1)} % of the area differs`);
    assert.ok(dn.fraction > 0.005, 'the naive copy is drawn differently');
    saveArtifact('targets-naive.png', await page.screenshot());
    await page.getByRole('checkbox', { name: 'Naive copy (rotations)' }).uncheck();
    // wrists and ankles on the solved ones (two-bone IK): the rig's arms bend to the solve's hands
    await page.getByRole('checkbox', { name: 'Hands and feet on the solve (IK)' }).check();
    await page.locator('.app[data-target-ik="on"]').waitFor({ timeout: 30_000 });
    await page.waitForTimeout(300);
    const ik = await canvasClip(area);
    const di = await probe.diff(b, ik);
    t.diagnostic(
      `limb IK vs plain solved motion at frame 150: ${(100 * di.fraction).toFixed(1)} % of the area differs`,
    );
    // With the rig shape term (#11) the rig's joints already land within ~5 mm of the solve, so
    // the IK pose barely moves the limbs (0.0 % of the area measured at frame 150): it must draw and
    // must not pull the rig off the solved pose.
    assert.ok(di.fraction < 0.02, `the IK pose stays on the solved one (${(100 * di.fraction).toFixed(2)} %)`);
    saveArtifact('targets-ik.png', await page.screenshot());
    await page.getByRole('checkbox', { name: 'Hands and feet on the solve (IK)' }).uncheck();
    await page.locator('.app[data-target-ik="off"]').waitFor({ timeout: 30_000 });

    await page.getByRole('checkbox', { name: 'Target characters' }).uncheck();
    await viewIs('skinned', '0', 5000);
    assert.equal((await view()).characters, '2', 'the capsule figures are back');
    saveArtifact('targets-capsules.png', await page.screenshot());
    await page.getByRole('checkbox', { name: 'Target characters' }).check();
    await viewIs('skinned', '2', 5000);
  },
);

test(
  "Export glTF: one GLB per character that GLTFLoader reads with the rig's joints, skin and animation",
  {
    timeout: 120_000,
  },
  async () => {
    const downloads = await downloadsOf(page, 'Export glTF', 2);
    assert.deepEqual(downloads.map((d) => d.suggestedFilename()).sort(), ['Follow.glb', 'Lead.glb']);
    const frames = Number(await page.getByRole('slider', { name: 'Timeline', exact: true }).getAttribute('max')) + 1;
    const expect = {
      // GLTFLoader drops the ':' of Mixamo's names (three's PropertyBinding reserves it)
      'Lead.glb': ['pelvis', 'lowerarm_l', 'hand_r', 'upperarm_twist_01_l'],
      'Follow.glb': ['mixamorigHips', 'mixamorigLeftForeArm'],
    };
    for (const d of downloads) {
      const gltf = await parseGLB(fs.readFileSync(await d.path()));
      const names = [];
      let skinned = null;
      gltf.scene.traverse((o) => {
        if (o.isBone) names.push(o.name);
        if (o.isSkinnedMesh) skinned = o;
      });
      for (const n of expect[d.suggestedFilename()])
        assert.ok(names.includes(n), `${d.suggestedFilename()}: joint ${n}`);
      assert.ok(skinned && skinned.skeleton.bones.length >= 25, 'a skinned mesh bound to the skeleton');
      assert.ok(skinned.geometry.attributes.position.count > 500, "the rig's mesh");
      assert.equal(gltf.animations.length, 1);
      const clip = gltf.animations[0];
      assert.ok(clip.tracks.length >= 25, `a track per joint (${clip.tracks.length})`);
      assert.ok(Math.abs(clip.duration - (frames - 1) / 30) < 0.05, `length ${clip.duration} s for ${frames} frames`);
      let moved = 0; // the largest change of any joint's rotation from the first key
      for (const q of clip.tracks.filter((tr) => tr.name.endsWith('.quaternion'))) {
        for (let k = 4; k < q.values.length; k++) moved = Math.max(moved, Math.abs(q.values[k] - q.values[k % 4]));
      }
      assert.ok(moved > 0.01, 'the joints rotate over the clip');
    }
  },
);

test("Export BVH: each character in its rig's hierarchy and joint names", { timeout: 120_000 }, async () => {
  const downloads = await downloadsOf(page, 'Export BVH', 2);
  const lead = downloads.find((d) => d.suggestedFilename() === 'Lead.bvh');
  const bvh = parseBVH(fs.readFileSync(await lead.path(), 'utf8'), { file: 'Lead.bvh' });
  const names = bvh.joints.filter((j) => !j.isEndSite).map((j) => j.name);
  const want = ['root', 'pelvis', 'spine_01', 'lowerarm_twist_01_l', 'ball_r'];
  assert.ok(
    want.every((n) => names.includes(n)),
    names.join(','),
  );
  assert.equal(names.length, 31, 'every joint of the mannequin');
  assert.ok(bvh.frameCount > 100);
});

test(
  'a share link carries the rigs and the mapping: a second context sees the same characters',
  {
    timeout: 240_000,
  },
  async (t) => {
    // an entry changed by hand first, so the shared mapping is not just the automatic one
    await page.getByTestId('target-Follow').getByText('Joint mapping').click();
    await page.getByLabel('Follow mixamorig:LeftToe_End source').selectOption('');
    await solved(150_000);
    const rows = (p) =>
      p
        .locator('[data-testid="mapping-Follow"] tbody tr')
        .evaluateAll((trs) => trs.map((r) => [r.dataset.joint, r.dataset.source, r.dataset.edited]));
    const mine = { lead: await lengthScales(0), follow: await lengthScales(1), rows: await rows(page) };
    assert.deepEqual(
      mine.rows.find((r) => r[0] === 'mixamorig:LeftToe_End'),
      ['mixamorig:LeftToe_End', '', 'true'],
    );
    await page.getByRole('button', { name: 'Share', exact: true }).click();
    const field = page.getByRole('textbox', { name: 'Share link' });
    await field.waitFor({ timeout: 60_000 });
    const link = await field.inputValue();
    const id = link.replace(/^.*\/s\//, '');
    const body = await (await fetch(`${server.url}/api/shares/${id}`)).json();
    assert.equal(body.scene.rigs.length, 2, 'two rigs uploaded with the share');
    assert.deepEqual(
      body.scene.targets.map((x) => x.file),
      ['mannequin.glb', 'mixamo.fbx'],
    );
    assert.equal(body.scene.targets[1].mapping.joints['mixamorig:LeftToe_End'], null);

    const other = await openPage(browser, link);
    try {
      const p = other.page;
      await p.locator('.app[data-scene-state="ready"][data-result="stored"]').waitFor({ timeout: 60_000 });
      await p.locator('[data-testid="target-Lead"][data-target="mannequin.glb"]').waitFor({ timeout: 60_000 });
      await p.locator('[data-testid="target-Follow"][data-target="mixamo.fbx"]').waitFor({ timeout: 60_000 });
      await p.getByTestId('target-Follow').getByText('Joint mapping').click();
      assert.deepEqual(await rows(p), mine.rows, 'the same mapping, row for row (the hand edit marked)');
      await viewIs('skinned', '2', 60_000, p);
      const scales = (c) => p.evaluate((i) => window.duetSolveInput.lengthScales(i), c);
      const theirs = { lead: await scales(0), follow: await scales(1) };
      assert.deepEqual(theirs.lead, mine.lead, 'the same length targets for Lead');
      assert.deepEqual(theirs.follow, mine.follow, 'the same length targets for Follow');
      assert.equal(await p.locator('.app').evaluate((e) => e.dataset.solves), '0', 'shown as stored, nothing solved');
      t.diagnostic(`share ${id}: ${body.scene.clips.length} stored files (2 clips, 2 rigs)`);
      saveArtifact('targets-share-opened.png', await p.screenshot());
      assert.deepEqual(other.errors, []);
    } finally {
      await other.context.close();
    }
  },
);

test('no page errors or failed requests', () => {
  assert.deepEqual(errors, []);
});

// End-to-end: the glTF export of the capture skeleton is a rig (issue #17). On the solved demo,
// Export glTF gives one GLB in which each character is a skeleton (its joints named as in the
// input) with its capsules skinned to it and the animation on the joints (rotations, and
// translations that put each joint on the solver's: web/src/app/export-gltf.js). Read back two ways:
// three.js's GLTFLoader (the skinned meshes, their bones, the clip played with an
// AnimationMixer) and Blender's own glTF importer (scripts/blender/gltf_joints.py: the
// armatures and their bones' heads); at a few frames both put every joint within 1 mm of the
// solver's joints at the export frames (core/solver/export-frames.js exportJointTracks).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { startServer, REPO_ROOT } from './helpers/server.js';
import { launchBrowser, openPage } from './helpers/browser.js';
import { DEMO_PAIR, DEMO_SCALES } from '../../core/demo/demo-defaults.js';
import { makeScene } from '../../core/scene/scene.js';
import { buildSolverInput } from '../../core/solver/solver-input.js';
import { exportJointTracks, exportTimes } from '../../core/solver/export-frames.js';
import { demoCharacters, waitSolved } from './helpers/editor.js';

const TOLERANCE_M = 0.001;
let server, browser, page, glbFile, scene, tracks, frames, errors;

const parseGLB = (buf) =>
  new Promise((resolve, reject) => {
    new GLTFLoader().parse(buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength), '', resolve, reject);
  });

/** Worst distance (metres) of joints ({ name: [x, y, z] } or a function of the joint) to the solver's at frame f. */
function worstAgainstSolver(c, f, jointAt) {
  const solved = tracks[c](f);
  let worst = 0,
    at = '';
  scene.characters[c].joints.forEach((j, k) => {
    const p = jointAt(j.name, k);
    const d = Math.hypot(p[0] - solved[3 * k], p[1] - solved[3 * k + 1], p[2] - solved[3 * k + 2]);
    if (d > worst) [worst, at] = [d, j.name];
  });
  return { worst, at };
}

before(async () => {
  server = await startServer();
  browser = await launchBrowser();
  ({ page, errors } = await openPage(browser, `${server.url}/`, { viewport: { width: 1366, height: 768 } }));
  await page.locator('.app[data-scene-state="ready"]').waitFor({ timeout: 60_000 });
  const characters = await demoCharacters(server.url);
  scene = makeScene(characters);
  const input = buildSolverInput(scene, { fps: 30 });
  await page.locator(`[data-testid="measures"][data-scale="${DEMO_SCALES.join(',')}"]`).waitFor({ timeout: 150_000 });
  await waitSolved(page, 150_000);
  const shown = await page.evaluate(() => window.duetView.track());
  assert.equal(shown.positions.length, input.positions.length);
  const times = exportTimes(scene, input);
  tracks = exportJointTracks(scene, input, Float64Array.from(shown.positions), times);
  frames = [0, Math.round(times.length / 2), times.length - 1];
  const [download] = await Promise.all([
    page.waitForEvent('download', { timeout: 60_000 }),
    page.getByRole('button', { name: 'Export glTF' }).click(),
  ]);
  glbFile = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'duet-e2e-gltf-')), download.suggestedFilename());
  await download.saveAs(glbFile);
});

after(async () => {
  await browser?.close();
  await server?.stop();
});

test("three's GLTFLoader: a skinned skeleton per character, joints named as input, on the solver's", async (t) => {
  const gltf = await parseGLB(fs.readFileSync(glbFile));
  const meshes = [];
  gltf.scene.traverse((o) => o.isSkinnedMesh && meshes.push(o));
  assert.equal(meshes.length, 2, 'one skinned mesh per character');
  meshes.forEach((m, c) => {
    const names = scene.characters[c].joints.map((j) => j.name);
    // GLTFLoader makes node names unique in the scene (the second "Hips" is "Hips_1"): the glTF's own names
    const gltfNames = m.skeleton.bones.map((b) => gltf.parser.json.nodes[gltf.parser.associations.get(b).nodes].name);
    assert.deepEqual(gltfNames, names, `${DEMO_PAIR.characters[c]}: the input's joints, in order`);
    const weights = m.geometry.attributes.skinWeight;
    const used = new Set();
    for (let k = 0; k < weights.count; k++) used.add(m.geometry.attributes.skinIndex.getX(k));
    assert.ok(used.size > 15, `the capsules are skinned to ${used.size} joints`);
  });
  assert.equal(gltf.animations.length, 1);
  const targets = new Set(gltf.animations[0].tracks.map((tr) => tr.name.split('.')[0]));
  assert.ok(targets.size >= 2 * 30, `the animation is on the joints (${targets.size} animated nodes)`);
  assert.equal(gltf.scene.getObjectsByProperty('isMesh', true).filter((o) => !o.isSkinnedMesh).length, 0);

  const mixer = new THREE.AnimationMixer(gltf.scene);
  mixer.clipAction(gltf.animations[0]).play();
  const frameTime = scene.characters[0].frameTime;
  const w = new THREE.Vector3();
  for (const f of frames) {
    mixer.setTime(f * frameTime);
    gltf.scene.updateMatrixWorld(true);
    meshes.forEach((m, c) => {
      const { worst, at } = worstAgainstSolver(c, f, (_, k) =>
        w.setFromMatrixPosition(m.skeleton.bones[k].matrixWorld).toArray(),
      );
      t.diagnostic(`three, ${DEMO_PAIR.characters[c]} frame ${f}: worst joint ${(worst * 1000).toFixed(3)} mm (${at})`);
      assert.ok(
        worst < TOLERANCE_M,
        `${DEMO_PAIR.characters[c]} frame ${f}: ${at} ${(worst * 1000).toFixed(3)} mm off`,
      );
    });
  }
});

test("Blender's glTF importer: an armature per character with the input's joints, on the solver's joints", (t) => {
  const out = path.join(path.dirname(glbFile), 'joints.json');
  const fps = Math.round(1 / scene.characters[0].frameTime);
  const r = spawnSync(
    'blender',
    [
      '-b',
      '--factory-startup',
      '--python',
      path.join(REPO_ROOT, 'scripts/blender/gltf_joints.py'),
      '--',
      '--glb',
      glbFile,
      '--out',
      out,
      '--fps',
      String(fps),
      '--frames',
      frames.join(','),
    ],
    { encoding: 'utf8', timeout: 180_000 },
  );
  assert.ifError(r.error); // blender missing or timed out (scripts/setup.sh --test installs it)
  assert.equal(r.status, 0, `blender failed: ${r.stderr.slice(-2000)}`);
  const got = JSON.parse(fs.readFileSync(out, 'utf8'));
  const list = Object.values(got.characters);
  assert.equal(list.length, 2, 'two armatures with a skinned mesh');
  scene.characters.forEach((ch, c) => {
    const arm = got.characters[`${DEMO_PAIR.characters[c]}-capsules`];
    assert.ok(arm, `${DEMO_PAIR.characters[c]}'s capsules on an armature`);
    assert.deepEqual(
      arm.bones,
      ch.joints.map((j) => j.name),
      'bones named as the input joints',
    );
    const deforming = Object.values(arm.weightedVertices).filter((n) => n > 0).length;
    assert.ok(deforming > 15, `${deforming} bones deform the capsules`);
    for (const f of frames) {
      const { worst, at } = worstAgainstSolver(c, f, (name) => arm.frames[String(f)][name]);
      t.diagnostic(
        `Blender, ${DEMO_PAIR.characters[c]} frame ${f}: worst joint ${(worst * 1000).toFixed(3)} mm (${at})`,
      );
      assert.ok(
        worst < TOLERANCE_M,
        `${DEMO_PAIR.characters[c]} frame ${f}: ${at} ${(worst * 1000).toFixed(3)} mm off`,
      );
    }
  });
  assert.deepEqual(errors, []);
});

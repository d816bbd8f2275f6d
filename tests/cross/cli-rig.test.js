// duet retarget --target / duet map end to end: the mapping JSON round trip, clear errors with
// no outputs for bad rigs and mappings, the capture's own BVH as target reproducing today's
// scaled-copy output, and the exported GLB read back by three's GLTFLoader (not the project's
// reader) agreeing with the exported BVH and the solve.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { parseBVH } from '../../core/formats/bvh.js';
import { forwardKinematics } from '../../core/scene/fk.js';
import { cmuTakes, repoRoot } from '../data-dir.js';

const [A, B] = cmuTakes()[0];
const rigs = path.join(repoRoot, 'tests/fixtures/rigs');
const cli = (args) => spawnSync(process.execPath, [path.join(repoRoot, 'bin/duet.js'), ...args], { encoding: 'utf8' });
const tmp = (name) => fs.mkdtempSync(path.join(os.tmpdir(), `duet-rig-${name}-`));

/** Joint world positions (metres) of a BVH file per frame: Map name -> Float64Array(3F). */
function bvhJoints(file) {
  const ch = parseBVH(fs.readFileSync(file, 'utf8'), { file, unitMeters: /\.bvh$/.test(file) ? undefined : 1 });
  const p = new Float64Array(3 * ch.joints.length);
  const out = new Map(ch.joints.map((j) => [j.name, new Float64Array(3 * ch.frameCount)]));
  for (let f = 0; f < ch.frameCount; f++) {
    forwardKinematics(ch, f, p);
    ch.joints.forEach((j, i) => {
      for (let k = 0; k < 3; k++) out.get(j.name)[3 * f + k] = p[3 * i + k] * ch.unitMeters;
    });
  }
  return { out, frames: ch.frameCount, fps: 1 / ch.frameTime };
}

/** The same from a GLB through three's GLTFLoader and AnimationMixer. */
async function glbJoints(file, names, frames, fps) {
  const bytes = fs.readFileSync(file);
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  const gltf = await new Promise((res, rej) => new GLTFLoader().parse(buffer, '', res, rej));
  const mixer = new THREE.AnimationMixer(gltf.scene);
  const action = mixer.clipAction(gltf.animations[0]);
  action.setLoop(THREE.LoopOnce);
  action.clampWhenFinished = true;
  action.play();
  const nodes = new Map();
  gltf.scene.traverse((o) => nodes.set(o.userData.name ?? o.name, o));
  const out = new Map(names.map((n) => [n, new Float64Array(3 * frames)]));
  const v = new THREE.Vector3();
  for (let f = 0; f < frames; f++) {
    mixer.setTime(f / fps);
    gltf.scene.updateMatrixWorld(true);
    for (const n of names) {
      nodes.get(n).getWorldPosition(v);
      out.get(n).set([v.x, v.y, v.z], 3 * f);
    }
  }
  return { out, skinned: Boolean(gltf.scene.getObjectByProperty('isSkinnedMesh', true)) };
}

const maxDistance = (a, b) => {
  let w = 0;
  for (let i = 0; i < a.length; i += 3) {
    w = Math.max(w, Math.hypot(a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]));
  }
  return w;
};

test('duet map prints the mapping that --map reads back', () => {
  const out = tmp('map');
  const r = cli(['map', path.join(rigs, 'mannequin.glb'), '--source', A]);
  assert.equal(r.status, 0, r.stderr);
  const m = JSON.parse(r.stdout);
  assert.equal(m.format, 'duet-mapping/1');
  assert.equal(m.joints.upperarm_l.source, 'LeftArm');
  assert.match(m.joints.upperarm_twist_01_l.reason, /follows parent/);
  // the user edits it: the left hand follows its forearm instead
  m.joints.hand_l = { source: null, reason: 'edited' };
  const mapFile = path.join(out, 'map.json');
  fs.writeFileSync(mapFile, JSON.stringify(m));
  const report = path.join(out, 'report.json');
  const run = cli([
    'retarget',
    A,
    B,
    '--target',
    `0=${path.join(rigs, 'mannequin.glb')}`,
    '--map',
    `0=${mapFile}`,
    '--end',
    '60',
    '--out',
    out,
    '--report',
    report,
    '--quiet',
    '--threads',
    '2',
  ]);
  assert.equal(run.status, 0, run.stderr);
  const rep = JSON.parse(fs.readFileSync(report, 'utf8'));
  assert.equal(rep.characters[0].target.rig, 'mannequin');
  assert.equal(rep.characters[0].target.mapping.joints.hand_l.source, null);
  const [a, b] = [A, B].map((f) => path.basename(f, '.bvh'));
  for (const f of [`${a}.glb`, `${a}.bvh`, `${b}.bvh`]) assert.ok(fs.existsSync(path.join(out, f)), f);
  assert.ok(!fs.existsSync(path.join(out, `${b}.glb`)), 'no GLB for the character without a rig');
});

test('bad rigs and mappings: one clear line naming the file, non-zero exit, nothing written', () => {
  const out = path.join(tmp('bad'), 'out');
  const bad = (args, re) => {
    const r = cli(['retarget', A, B, ...args, '--end', '30', '--out', out, '--quiet']);
    assert.notEqual(r.status, 0, r.stderr);
    assert.match(r.stderr, re);
    assert.equal(r.stderr.trim().split('\n').length, 1, r.stderr);
    assert.doesNotMatch(r.stderr, /at .*\.js:\d+/); // no stack trace
    assert.ok(!fs.existsSync(out), 'no output directory');
  };
  bad(['--target', `0=${path.join(rigs, 'no-skeleton.glb')}`], /no-skeleton\.glb has no skeleton/);
  bad(
    ['--target', `1=${path.join(rigs, 'snake.glb')}`],
    /snake\.glb: the target snake is not a humanoid skeleton: found no hips/,
  );
  bad(['--target', `0=${path.join(rigs, 'missing.glb')}`], /cannot read the rig .*missing\.glb: no such file/);
  bad(['--target', `7=${path.join(rigs, 'mixamo.glb')}`], /--target: no character '7'/);
  const mapFile = path.join(path.dirname(out), 'bad-map.json');
  const m = JSON.parse(cli(['map', path.join(rigs, 'mixamo.glb'), '--source', A]).stdout);
  m.joints['mixamorig:Tail'] = { source: 'Hips' };
  m.joints['mixamorig:LeftArm'].source = 'LeftWing';
  fs.writeFileSync(mapFile, JSON.stringify(m));
  const withMap = ['--target', `0=${path.join(rigs, 'mixamo.glb')}`, '--map', `0=${mapFile}`];
  bad(withMap, /bad-map\.json: bad mapping: .*no target joint 'mixamorig:Tail'/);
  bad(withMap, /bad-map\.json: bad mapping: .*no source joint 'LeftWing'/);
  fs.writeFileSync(mapFile, '{ not json');
  bad(['--target', `0=${path.join(rigs, 'mixamo.glb')}`, '--map', `0=${mapFile}`], /bad-map\.json: not a JSON mapping/);
  const r = cli(['map', path.join(rigs, 'snake.glb'), '--source', A]);
  assert.notEqual(r.status, 0);
  assert.match(r.stderr, /duet map: snake\.glb: the target snake is not a humanoid skeleton/);
});

test("identity: the capture's own BVH as target: lengthScale 1, today's scaled-copy output within 1 mm", () => {
  const out = tmp('identity'),
    plain = tmp('plain');
  const report = path.join(out, 'report.json');
  // the user's uniform and per-segment scale on top: the rig grows with it as today's skeleton does
  const args = [
    A,
    B,
    '--end',
    '120',
    '--threads',
    '2',
    '--quiet',
    '--scale',
    '1.1,0.9',
    '--segment-scale',
    '0=arms:1.2',
  ];
  const r = cli(['retarget', ...args, '--target', `0=${A}`, '--target', `1=${B}`, '--out', out, '--report', report]);
  assert.equal(r.status, 0, r.stderr);
  // the rigs' files are written at the capture's rate, as the plain export
  const p = cli(['retarget', ...args, '--out', plain]);
  assert.equal(p.status, 0, p.stderr);
  const rep = JSON.parse(fs.readFileSync(report, 'utf8'));
  for (const c of rep.characters) {
    for (const s of c.target.lengthTargets) assert.ok(Math.abs(s.ratio - 1) < 1e-6, `${c.name} ${s.joint} ${s.ratio}`);
  }
  let worst = 0;
  for (const c of rep.characters) {
    const mine = bvhJoints(path.join(out, `${c.name}.bvh`)),
      today = bvhJoints(path.join(plain, `${c.name}.bvh`));
    assert.equal(mine.frames, today.frames);
    for (const [name, track] of today.out) {
      if (mine.out.has(name)) worst = Math.max(worst, maxDistance(track, mine.out.get(name)));
    }
  }
  assert.ok(worst < 1e-3, `worst ${(worst * 1000).toFixed(3)} mm`);
});

test("round trip: the GLB read by three's GLTFLoader matches the BVH export and the solve", async () => {
  const out = tmp('glb');
  const report = path.join(out, 'report.json');
  const r = cli([
    'retarget',
    A,
    B,
    '--target',
    `0=${path.join(rigs, 'vrm.glb')}`,
    '--target',
    `1=${B}`,
    '--end',
    '120',
    '--out',
    out,
    '--report',
    report,
    '--threads',
    '2',
    '--quiet',
  ]);
  assert.equal(r.status, 0, r.stderr);
  const rep = JSON.parse(fs.readFileSync(report, 'utf8'));
  for (const c of rep.characters) {
    const bvh = bvhJoints(path.join(out, `${c.name}.bvh`));
    const mapped = Object.entries(c.target.mapping.joints)
      .filter(([, e]) => e.source)
      .map(([n]) => n);
    const glb = await glbJoints(path.join(out, `${c.name}.glb`), mapped, bvh.frames, bvh.fps);
    let worst = 0;
    for (const n of mapped) worst = Math.max(worst, maxDistance(glb.out.get(n), bvh.out.get(n)));
    assert.ok(worst < 1e-3, `${c.name}: GLB vs BVH ${(worst * 1000).toFixed(3)} mm`);
    if (c.target.mesh) assert.ok(glb.skinned, `${c.name}: the GLB keeps the rig's skinned mesh`);
  }
  // against the solve: a rigid skeleton cannot follow the solve's own bone-length residuals (at
  // planted feet), so the capture's own skeleton as a rig is held to today's export bound
  const own = rep.characters[1].target.rigMaxDeviationMm;
  const today = rep.metrics.exportMaxDeviationMm;
  assert.ok(own <= today + 1e-6, `rig vs solve ${own} mm, today's export ${today} mm`);
});

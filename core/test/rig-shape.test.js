// The rigs' rigid shapes (rig/shape.js) the solver's rig shape term holds: the capture's own
// skeleton as a rig gives the solver none, and every shape of it holds in every reference frame
// (the identity costs nothing); a fixture rig's pelvis and chest hold its legs, spine, neck and arms at the rig's
// rest offsets; the clusters reach the scene buffer as section RSHP (the capture's radii as CRAD).
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { parseBVH } from '../formats/bvh.js';
import { makeScene } from '../scene/scene.js';
import { buildSolverInput, encodeSolverInput } from '../solver/solver-input.js';
import { autoMap, validateMapping } from '../rig/mapping.js';
import { rigFromCharacter, rigRestPose } from '../rig/rig.js';
import { fitRotation } from '../solver/fit-rotations.js';
import { rigShapeClusters } from '../rig/shape.js';
import { readRig } from '../rig/read-rig.js';
import { cmuFiles, repoRoot } from '../../tests/data-dir.js';

const text = fs.readFileSync(cmuFiles()[0], 'utf8');
const source = parseBVH(text, { file: 'a.bvh', name: 'A' });
const scene = makeScene([source]);
const setup = (rig, end = 60) => {
  const targetToSource = validateMapping(autoMap(source, rig), source, rig);
  return buildSolverInput(scene, { fps: 30, end, targets: [{ rig, targetToSource }] });
};
const sub = (P, i, j) => [P[3 * i] - P[3 * j], P[3 * i + 1] - P[3 * j + 1], P[3 * i + 2] - P[3 * j + 2]];
const apply = (m, v) => [0, 1, 2].map((r) => m[3 * r] * v[0] + m[3 * r + 1] * v[1] + m[3 * r + 2] * v[2]);

/** The largest residual |(x_i - x_r) - R o_i| of clusters over the input's frames (metres), R by Kabsch. */
function worstResidual(input, clusters = input.shapeClusters) {
  let worst = 0;
  for (let f = 0; f < input.frames; f++) {
    const P = input.positions.subarray(f * input.vertices * 3, (f + 1) * input.vertices * 3);
    for (const c of clusters) {
      const ds = c.points.map((p) => sub(P, p.vertex, c.root));
      const R = fitRotation(
        c.points.map((p) => p.offset),
        ds,
      );
      c.points.forEach((p, i) => {
        const r = apply(R, p.offset);
        worst = Math.max(worst, Math.hypot(ds[i][0] - r[0], ds[i][1] - r[1], ds[i][2] - r[2]));
      });
    }
  }
  return worst;
}

test('the capture itself as the rig: no cluster for the solver; every shape of it holds in the reference', async () => {
  for (const rig of [rigFromCharacter(source), await readRig(new TextEncoder().encode(text), { file: 'a.bvh' })]) {
    const input = setup(rig);
    // every shape of the capture's own skeleton is a bone of its own length: the bone term's
    assert.equal(input.shapeClusters.length, 0, rig.name);
    // all of them (no bone known to hold its length): satisfied by every reference frame
    const t2s = validateMapping(autoMap(source, rig), source, rig);
    const all = rigShapeClusters(source, input.vertexInfo.jointToVertex[0], rig, t2s, []);
    assert.ok(all.length > 10, `${all.length} shapes`);
    const worst = worstResidual(input, all);
    assert.ok(worst < 1e-6, `${rig.name}: ${(worst * 1000).toFixed(4)} mm`);
  }
});

test('a fixture rig: the pelvis holds the legs and spine, the chest the neck and arms, at rest offsets', async () => {
  const rig = await readRig(fs.readFileSync(`${repoRoot}/tests/fixtures/rigs/mixamo.glb`), { file: 'mixamo.glb' });
  const input = setup(rig, 10);
  const vertexOf = (name) => input.vertexInfo.jointToVertex[0][source.joints.findIndex((j) => j.name === name)];
  const P = rigRestPose(rig).positions,
    t = (n) => rig.joints.findIndex((j) => j.name === `mixamorig:${n}`);
  const of = (root) => input.shapeClusters.find((c) => c.root === vertexOf(root));
  const pelvis = of('Hips'),
    chest = of('Spine1');
  assert.deepEqual(
    new Set(pelvis.points.map((p) => p.vertex)),
    new Set([vertexOf('LeftUpLeg'), vertexOf('RightUpLeg'), vertexOf('Spine')]),
  );
  for (const arm of ['LeftArm', 'RightArm'])
    assert.ok(
      chest.points.some((p) => p.vertex === vertexOf(arm)),
      arm,
    );
  const leg = pelvis.points.find((p) => p.vertex === vertexOf('LeftUpLeg'));
  const want = sub(P, t('LeftUpLeg'), t('Hips'));
  assert.ok(Math.hypot(...leg.offset.map((x, k) => x - want[k])) < 1e-9);
  // the rig's hips point elsewhere than the capture's: the reference does not have this shape
  assert.ok(worstResidual(input) > 0.01);
  // section RSHP: 8 bytes of tag and length, 4 of count, 12 per cluster, 32 per point
  const points = input.shapeClusters.reduce((n, c) => n + c.points.length, 0);
  const plain = encodeSolverInput({ ...input, shapeClusters: [] }).length;
  const bytes = encodeSolverInput(input);
  assert.equal(bytes.length - plain, 12 + 12 * input.shapeClusters.length + 32 * points);
  // then section CRAD (the rig's skin changes the radii): 12 bytes and the capture's radius per bone
  const crad = 12 + 8 * input.bones.length;
  const tag = (at) => new TextDecoder().decode(bytes.subarray(at, at + 4));
  assert.equal(tag(plain - crad), 'RSHP');
  assert.equal(tag(bytes.length - crad), 'CRAD');
});

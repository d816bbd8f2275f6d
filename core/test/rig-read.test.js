// readRig on the fixture rigs (tests/fixtures/rigs, made by scripts/make-rig-fixtures.sh):
// both formats of each rig against Blender's own numbers (rigs.json: bone heads and mesh
// sizes as the Blender script built them, not as any reader saw them), and against each other.
//   node --test core/test/rig-read.test.js

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { Matrix4, Quaternion, Vector3 } from 'three';
import { readRig } from '../rig/read-rig.js';

const DIR = fileURLToPath(new URL('../../tests/fixtures/rigs/', import.meta.url));
const DESIGN = JSON.parse(readFileSync(DIR + 'rigs.json', 'utf8'));
const HUMANOIDS = ['mixamo', 'mannequin', 'rigify', 'vrm'];
const MM = 0.001;
// each file is read once: the tests only look at the Rig, and FBX parsing is the slow part
const cache = new Map();
const load = (name) => {
  if (!cache.has(name)) cache.set(name, readRig(new Uint8Array(readFileSync(DIR + name)), { file: name }));
  return cache.get(name);
};
const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
const byName = (rig) => new Map(rig.joints.map((j) => [j.name, j]));

/** The world matrix of joint j composed from the root down through restLocal (rigid). */
function composed(rig, j) {
  const chain = [];
  for (let k = j; k >= 0; k = rig.joints[k].parent) chain.unshift(rig.joints[k]);
  const m = new Matrix4();
  for (const joint of chain) {
    const l = joint.restLocal;
    const one = new Vector3(1, 1, 1);
    m.multiply(new Matrix4().compose(new Vector3(...l.position), new Quaternion(...l.quaternion), one));
  }
  return m;
}

for (const name of [...HUMANOIDS, 'snake', 'quadruped']) {
  for (const ext of ['glb', 'fbx']) {
    test(`${name}.${ext}: joints, hierarchy and rest positions are Blender's`, async () => {
      const rig = await load(`${name}.${ext}`);
      const design = DESIGN[name];
      assert.equal(rig.source.format, ext);
      assert.equal(rig.name, name);
      assert.deepEqual(rig.warnings, []);
      assert.deepEqual(rig.joints.map((j) => j.name).sort(), design.joints.map((j) => j.name).sort());
      const joints = byName(rig);
      for (const d of design.joints) {
        const j = joints.get(d.name);
        assert.equal(j.parent < 0 ? null : rig.joints[j.parent].name, d.parent, `${d.name}'s parent`);
        const err = dist(j.restWorld.position, d.head);
        assert.ok(err < MM, `${d.name} is ${(err * 1000).toFixed(2)} mm from its designed head`);
      }
      rig.joints.forEach((j, i) => assert.ok(j.parent < i, 'parents come before children'));
    });

    test(`${name}.${ext}: restLocal composes to restWorld; inverseBind inverts it`, async () => {
      const rig = await load(`${name}.${ext}`);
      const p = new Vector3(),
        q = new Quaternion(),
        s = new Vector3();
      rig.joints.forEach((joint, j) => {
        composed(rig, j).decompose(p, q, s);
        assert.ok(dist(p.toArray(), joint.restWorld.position) < 1e-6, `${joint.name} position`);
        const turn = Math.abs(q.dot(new Quaternion(...joint.restWorld.quaternion)));
        assert.ok(Math.abs(turn - 1) < 1e-6, `${joint.name} turn`);
        const w = new Matrix4().compose(
          new Vector3(...joint.restWorld.position),
          new Quaternion(...joint.restWorld.quaternion),
          new Vector3(1, 1, 1),
        );
        const product = w.multiply(new Matrix4().fromArray(rig.mesh.inverseBind, 16 * j)).elements;
        const identity = new Matrix4().elements;
        product.forEach((v, k) => assert.ok(Math.abs(v - identity[k]) < 1e-5, `${joint.name} inverseBind`));
      });
    });

    test(`${name}.${ext}: the mesh has Blender's vertices and triangles, weights summing to 1`, async () => {
      const { mesh, joints } = await load(`${name}.${ext}`);
      const design = DESIGN[name];
      const n = mesh.positions.length / 3;
      assert.equal(n, design.vertices, 'vertices');
      assert.equal(mesh.indices.length / 3, design.triangles, 'triangles');
      assert.equal(mesh.skinIndex.length, 4 * n);
      assert.equal(mesh.skinWeight.length, 4 * n);
      assert.equal(mesh.normals.length, 3 * n);
      assert.equal(mesh.inverseBind.length, 16 * joints.length);
      let blended = 0;
      for (let v = 0; v < n; v++) {
        let sum = 0,
          used = 0;
        for (let k = 0; k < 4; k++) {
          const w = mesh.skinWeight[4 * v + k];
          sum += w;
          if (w > 0) {
            used++;
            assert.ok(mesh.skinIndex[4 * v + k] < joints.length, 'skin index is a joint');
          }
        }
        assert.ok(Math.abs(sum - 1) < 1e-6, `vertex ${v} weights sum to ${sum}`);
        if (used > 1) blended++;
      }
      assert.ok(blended > 0, 'some vertices blend two joints (the weights were carried, not flattened)');
      for (const i of mesh.indices) assert.ok(i < n);
      let lo = Infinity,
        hi = -Infinity;
      for (let v = 0; v < n; v++) {
        lo = Math.min(lo, mesh.positions[3 * v + 1]);
        hi = Math.max(hi, mesh.positions[3 * v + 1]);
      }
      assert.ok(Math.abs(hi - lo - design.height) < MM, `mesh height ${hi - lo} vs ${design.height}`);
      if (design.design_height) assert.ok(Math.abs(lo) < MM, 'the feet stand on the ground (y = 0)');
    });

    test(`${name}.${ext}: each vertex sits on the tube of a bone it is weighted to`, async () => {
      // the body is a tube of Blender's radius around each bone (closed by a vertex at each end
      // on the bone), so this checks the skinned
      // positions and that skinIndex names the right joints
      const rig = await load(`${name}.${ext}`);
      const { mesh } = rig;
      const design = new Map(DESIGN[name].joints.map((j) => [j.name, j]));
      for (let v = 0; v < mesh.positions.length / 3; v++) {
        const p = [0, 1, 2].map((a) => mesh.positions[3 * v + a]);
        let best = Infinity;
        for (let k = 0; k < 4; k++) {
          if (!(mesh.skinWeight[4 * v + k] > 0)) continue;
          const d = design.get(rig.joints[mesh.skinIndex[4 * v + k]].name);
          const off = segmentDistance(p, d.head, d.tail);
          if (d.radius > 0) best = Math.min(best, Math.abs(off - d.radius), off); // on the wall, or a cap's centre
        }
        assert.ok(best < MM, `vertex ${v} is ${best.toFixed(4)} m off the tube of its bones`);
      }
    });
  }

  test(`${name}: the FBX and the GLB agree within 1 mm`, async () => {
    const [a, b] = [await load(`${name}.glb`), await load(`${name}.fbx`)];
    const jb = byName(b);
    for (const j of a.joints) {
      const k = jb.get(j.name);
      assert.ok(dist(j.restWorld.position, k.restWorld.position) < MM, j.name);
      assert.equal(j.parent < 0 ? null : a.joints[j.parent].name, k.parent < 0 ? null : b.joints[k.parent].name);
    }
  });
}

function segmentDistance(p, a, b) {
  const ab = [0, 1, 2].map((i) => b[i] - a[i]),
    ap = [0, 1, 2].map((i) => p[i] - a[i]);
  const len2 = ab[0] ** 2 + ab[1] ** 2 + ab[2] ** 2;
  const t = len2 > 0 ? Math.max(0, Math.min(1, (ab[0] * ap[0] + ab[1] * ap[1] + ab[2] * ap[2]) / len2)) : 0;
  return dist(
    p,
    [0, 1, 2].map((i) => a[i] + t * ab[i]),
  );
}

/** Heights above the ground: the top of the mesh, and the designed joint heights. */
test('the humanoids have their designed heights and the designed differences between them', async () => {
  const heights = {};
  for (const name of HUMANOIDS) {
    const rig = await load(`${name}.glb`);
    let hi = -Infinity;
    for (let v = 1; v < rig.mesh.positions.length; v += 3) hi = Math.max(hi, rig.mesh.positions[v]);
    heights[name] = hi;
    assert.ok(Math.abs(hi - DESIGN[name].design_height) < MM, `${name} is ${hi.toFixed(4)} m tall`);
  }
  assert.ok(heights.mannequin > 1.84 && heights.rigify < 1.56, 'a tall and a short rig');
  // rigify: short legs, long torso; the hip joint is well below half the height
  const leg = async (name, thigh) => byName(await load(`${name}.fbx`)).get(thigh).restWorld.position[1] / heights[name];
  assert.ok((await leg('rigify', 'DEF-thigh.L')) < 0.46);
  assert.ok((await leg('mixamo', 'mixamorig:LeftUpLeg')) > 0.5);
});

/** Angle (degrees) of the upper arm below the horizontal, from the shoulder and wrist joints. */
async function armDrop(file, shoulder, wrist) {
  const j = byName(await load(file));
  const a = j.get(shoulder).restWorld.position,
    b = j.get(wrist).restWorld.position;
  return (Math.atan2(a[1] - b[1], Math.hypot(b[0] - a[0], b[2] - a[2])) * 180) / Math.PI;
}

test('A-pose rigs hold their arms measurably lower than T-pose rigs', async () => {
  for (const ext of ['glb', 'fbx']) {
    const mixamo = await armDrop(`mixamo.${ext}`, 'mixamorig:LeftArm', 'mixamorig:LeftHand');
    const vrm = await armDrop(`vrm.${ext}`, 'rightUpperArm', 'rightHand');
    const mannequin = await armDrop(`mannequin.${ext}`, 'upperarm_l', 'hand_l');
    const rigify = await armDrop(`rigify.${ext}`, 'DEF-upper_arm.R', 'DEF-hand.R');
    assert.ok(Math.abs(mixamo) < 0.5 && Math.abs(vrm) < 0.5, `T-poses: ${mixamo}, ${vrm}`);
    assert.ok(Math.abs(mannequin - 45) < 0.5, `mannequin arms ${mannequin} degrees down`);
    assert.ok(Math.abs(rigify - 40) < 0.5, `rigify arms ${rigify} degrees down`);
  }
});

test("the front is +Z and the character's left is +X in every format and axis convention", async () => {
  // mannequin.fbx is Z up, mixamo.fbx centimetres: both must come out the same way round
  for (const [file, left, toe] of [
    ['mannequin.fbx', 'hand_l', 'ball_l'],
    ['mixamo.fbx', 'mixamorig:LeftHand', 'mixamorig:LeftToeBase'],
    ['rigify.glb', 'DEF-hand.L', 'DEF-toe.L'],
    ['vrm.glb', 'leftHand', 'leftToes'],
  ]) {
    const j = byName(await load(file));
    assert.ok(j.get(left).restWorld.position[0] > 0.3, `${file}: left hand at +X`);
    assert.ok(j.get(toe).restWorld.position[2] > 0.1, `${file}: toes point to +Z`);
  }
});

test('VRM fingers and mannequin twist bones are joints with their parents', async () => {
  const vrm = byName(await load('vrm.glb'));
  for (const f of ['Thumb', 'Index', 'Middle']) assert.ok(vrm.has(`left${f}Proximal`) && vrm.has(`right${f}Distal`));
  const man = await load('mannequin.fbx');
  const twist = man.joints.find((j) => j.name === 'lowerarm_twist_01_l');
  assert.equal(man.joints[twist.parent].name, 'lowerarm_l');
  // the twist bone carries half the weight of the forearm's outer rings
  const t = man.joints.indexOf(twist);
  let weighted = 0;
  for (let k = 0; k < man.mesh.skinIndex.length; k++) {
    if (man.mesh.skinIndex[k] === t && man.mesh.skinWeight[k] > 0) weighted++;
  }
  assert.ok(weighted >= 16, `${weighted} vertices move with the twist bone`);
});

test('mannequin-ascii.fbx (ASCII FBX 7.4, Z up) reads as the binary mannequin.fbx it was converted from', async () => {
  const [text, binary] = [await load('mannequin-ascii.fbx'), await load('mannequin.fbx')];
  const head = readFileSync(DIR + 'mannequin-ascii.fbx', 'latin1').slice(0, 200);
  assert.match(head, /^; FBX 7\.4\.0 project file/);
  assert.equal(text.source.format, 'fbx');
  assert.deepEqual(text.warnings, []);
  assert.deepEqual(
    text.joints.map((j) => [j.name, j.parent]),
    binary.joints.map((j) => [j.name, j.parent]),
  );
  text.joints.forEach((j, i) => {
    assert.ok(dist(j.restWorld.position, binary.joints[i].restWorld.position) < 1e-6, j.name);
  });
  assert.equal(text.mesh.positions.length, binary.mesh.positions.length);
  let worst = 0;
  for (let k = 0; k < text.mesh.positions.length; k++) {
    worst = Math.max(worst, Math.abs(text.mesh.positions[k] - binary.mesh.positions[k]));
  }
  assert.ok(worst < 1e-6, `vertices agree (worst ${worst} m)`);
  assert.deepEqual(text.mesh.skinIndex, binary.mesh.skinIndex);
  assert.deepEqual(text.mesh.indices, binary.mesh.indices);
  const design = byName({ joints: DESIGN.mannequin.joints });
  for (const j of text.joints) assert.ok(dist(j.restWorld.position, design.get(j.name).head) < MM, j.name);
});

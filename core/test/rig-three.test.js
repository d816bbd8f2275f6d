// An independent check of readRig: three's own loaders, used directly as the viewer would use
// them, must put every bone and every skinned vertex where the Rig says. The GLBs are metres
// and Y up as loaded; of the FBX files, rigify and vrm are too (Y up, UnitScaleFactor 100).
//   node --test core/test/rig-three.test.js

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { Vector3 } from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { FBXLoader } from 'three/addons/loaders/FBXLoader.js';
import { readRig } from '../rig/read-rig.js';

const DIR = fileURLToPath(new URL('../../tests/fixtures/rigs/', import.meta.url));
const MM = 0.001;
const arrayBuffer = (name) => {
  const b = readFileSync(DIR + name);
  return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength);
};
const rigOf = (name) => readRig(new Uint8Array(readFileSync(DIR + name)), { file: name });

function skinnedMeshes(root) {
  const out = [];
  root.updateMatrixWorld(true);
  root.traverse((o) => {
    if (o.isSkinnedMesh) out.push(o);
  });
  return out;
}

for (const name of ['mixamo', 'mannequin', 'rigify', 'vrm', 'snake']) {
  test(`${name}.glb: GLTFLoader's bones and skinned vertices are the Rig's`, async () => {
    const gltf = await new GLTFLoader().parseAsync(arrayBuffer(`${name}.glb`), '');
    const rig = await rigOf(`${name}.glb`);
    const [mesh] = skinnedMeshes(gltf.scene);
    const joints = new Map(rig.joints.map((j) => [j.name, j]));
    assert.equal(mesh.skeleton.bones.length, rig.joints.length);
    for (const bone of mesh.skeleton.bones) {
      const p = new Vector3().setFromMatrixPosition(bone.matrixWorld).toArray();
      const j = joints.get(bone.userData.name);
      assert.ok(j, `bone ${bone.userData.name} is a joint`);
      assert.ok(Math.hypot(...p.map((v, a) => v - j.restWorld.position[a])) < 1e-6, bone.userData.name);
    }
    // three's getVertexPosition applies the skinning; glTF vertices keep their order in the Rig
    const v = new Vector3();
    const n = mesh.geometry.attributes.position.count;
    assert.equal(rig.mesh.positions.length / 3, n);
    for (let i = 0; i < n; i++) {
      mesh.getVertexPosition(i, v).applyMatrix4(mesh.matrixWorld);
      const p = rig.mesh.positions;
      const d = Math.hypot(v.x - p[3 * i], v.y - p[3 * i + 1], v.z - p[3 * i + 2]);
      assert.ok(d < 1e-5, `vertex ${i} is ${d} m from three's`);
    }
  });
}

for (const name of ['rigify', 'vrm']) {
  test(`${name}.fbx: FBXLoader's bones are the Rig's`, async () => {
    const root = new FBXLoader().parse(arrayBuffer(`${name}.fbx`), '');
    const rig = await rigOf(`${name}.fbx`);
    const [mesh] = skinnedMeshes(root);
    const rest = new Map(rig.joints.map((j) => [j.name.replace(/[.:]/g, ''), j.restWorld.position]));
    assert.equal(mesh.skeleton.bones.length, rig.joints.length);
    for (const bone of mesh.skeleton.bones) {
      const p = new Vector3().setFromMatrixPosition(bone.matrixWorld).toArray();
      const r = rest.get(bone.name); // three's node names lose '.' and ':'
      assert.ok(r, `bone ${bone.name} is a joint`);
      assert.ok(Math.hypot(...p.map((v, a) => v - r[a])) < MM, bone.name);
    }
  });
}

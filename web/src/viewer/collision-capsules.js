// The solver's collision capsules (one per bone, the radius the solver uses) as translucent
// wire-like shells over the figures. Plain data in: a vertex track { count, positionsAt } and
// bones [{ a, b, radius, character }] (vertex indices, metres).
import * as THREE from 'three';
import { trackOverlay } from './track-overlay.js';

const CYL = new THREE.CylinderGeometry(1, 1, 1, 12, 1, true);
const SPH = new THREE.SphereGeometry(1, 12, 8);
const Y = new THREE.Vector3(0, 1, 0);

export function createCollisionCapsules() {
  const group = new THREE.Group();
  group.name = 'collision-capsules';
  group.visible = false;
  const material = new THREE.MeshBasicMaterial({
    color: 0x9fe0ff,
    transparent: true,
    opacity: 0.16,
    depthWrite: false,
    wireframe: false,
  });
  const wire = new THREE.MeshBasicMaterial({
    color: 0x9fe0ff,
    transparent: true,
    opacity: 0.35,
    depthWrite: false,
    wireframe: true,
  });
  let meshes = [];
  const { update, handle } = trackOverlay(group, (p) => draw(p));
  let bones = [];
  const a = new THREE.Vector3(),
    b = new THREE.Vector3(),
    mid = new THREE.Vector3(),
    dir = new THREE.Vector3();
  const q = new THREE.Quaternion(),
    s = new THREE.Vector3(),
    m4 = new THREE.Matrix4(),
    noRot = new THREE.Quaternion();

  function rebuild() {
    for (const m of meshes) {
      group.remove(m);
      m.dispose();
    }
    meshes = [];
    if (!bones.length) return;
    const n = bones.length;
    const cyl = new THREE.InstancedMesh(CYL, material, n);
    const cylWire = new THREE.InstancedMesh(CYL, wire, n);
    const sph = new THREE.InstancedMesh(SPH, material, 2 * n);
    meshes = [cyl, cylWire, sph];
    for (const m of meshes) {
      m.frustumCulled = false;
      m.renderOrder = 3;
      group.add(m);
    }
    update();
  }

  function draw(p) {
    if (!p || !meshes.length) return;
    const [cyl, cylWire, sph] = meshes;
    bones.forEach((bone, i) => {
      a.fromArray(p, 3 * bone.a);
      b.fromArray(p, 3 * bone.b);
      dir.subVectors(b, a);
      const len = dir.length();
      if (len > 1e-9) q.setFromUnitVectors(Y, dir.multiplyScalar(1 / len));
      else q.identity();
      mid.addVectors(a, b).multiplyScalar(0.5);
      m4.compose(mid, q, s.set(bone.radius, len, bone.radius));
      cyl.setMatrixAt(i, m4);
      cylWire.setMatrixAt(i, m4);
      s.setScalar(bone.radius);
      sph.setMatrixAt(2 * i, m4.compose(a, noRot, s));
      sph.setMatrixAt(2 * i + 1, m4.compose(b, noRot, s));
    });
    for (const m of meshes) m.instanceMatrix.needsUpdate = true;
  }

  return handle({
    count: () => bones.length,
    setBones(list) {
      bones = list ?? [];
      rebuild();
    },
    dispose() {
      for (const m of meshes) m.dispose();
      material.dispose();
      wire.dispose();
    },
  });
}

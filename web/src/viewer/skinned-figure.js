// One target character as the user made it: its bones and skinned mesh (three's SkinnedMesh,
// skinned on the GPU) posed per frame from local joint rotations and the hips' translation.
// A rig without a mesh (a BVH, a skeleton-only file) is drawn as capsules from the posed
// joints' world positions instead. Plain data in, no scene model:
//   createSkinnedFigure({ name, color, joints: [{ name, parent, position, quaternion }] (rest,
//     local), mesh: { positions, normals, indices, skinIndex, skinWeight, inverseBind } | null })
//   figure.setMotion({ frames, quaternions (F*J*4 local), hipsLocal (F*3), world (F*J*3), hips,
//     restPositions? (3J: the bones' offsets when the character is scaled; the skin stretches) })
import * as THREE from 'three';
import { createCapsuleFigure } from './capsule-figure.js';
import { sharedMaterial } from './shared-materials.js';

export function createSkinnedFigure({ name = 'target', color = '#9aa7b8', joints, mesh }) {
  const J = joints.length;
  const group = new THREE.Group();
  group.name = `${name}-target`;
  const bones = joints.map((j) => {
    const b = new THREE.Bone();
    b.name = j.name;
    b.position.fromArray(j.position);
    b.quaternion.fromArray(j.quaternion);
    return b;
  });
  joints.forEach((j, t) => (j.parent < 0 ? group.add(bones[t]) : bones[j.parent].add(bones[t])));
  const rest = bones.map((b) => ({ p: b.position.clone(), q: b.quaternion.clone() }));

  let skinned = null,
    capsules = null;
  if (mesh) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(mesh.positions, 3));
    if (mesh.normals) g.setAttribute('normal', new THREE.BufferAttribute(mesh.normals, 3));
    g.setAttribute('skinIndex', new THREE.Uint16BufferAttribute(mesh.skinIndex, 4));
    g.setAttribute('skinWeight', new THREE.BufferAttribute(mesh.skinWeight, 4));
    g.setIndex(new THREE.BufferAttribute(mesh.indices, 1));
    if (!mesh.normals) g.computeVertexNormals();
    const hex = new THREE.Color(color).getHexString();
    const material = sharedMaterial(
      `skin ${hex}`,
      () => new THREE.MeshStandardMaterial({ color: `#${hex}`, roughness: 0.6, metalness: 0.05 }),
    );
    skinned = new THREE.SkinnedMesh(g, material);
    skinned.name = `${name}-body`;
    skinned.castShadow = true;
    skinned.receiveShadow = true;
    skinned.frustumCulled = false; // the bounding sphere is the rest pose's; the character walks away from it
    const inverses = bones.map((_, t) => new THREE.Matrix4().fromArray(mesh.inverseBind, 16 * t));
    group.updateMatrixWorld(true);
    // the rig's world is the group's: bind with an identity bind matrix, as the reader defines it
    skinned.bind(new THREE.Skeleton(bones, inverses), new THREE.Matrix4());
    group.add(skinned);
  }

  let motion = null,
    current = 0;
  const parents = Int32Array.from(joints, (j) => j.parent);
  const jointNames = joints.map((j) => j.name);

  function setFrame(frame) {
    current = frame;
    if (!motion) return;
    const f = Math.max(0, Math.min(motion.frames - 1, frame | 0));
    if (capsules) {
      capsules.setFrame(f);
      return;
    }
    for (let t = 0; t < J; t++) {
      bones[t].quaternion.fromArray(motion.quaternions, (f * J + t) * 4);
      if (t === motion.hips) bones[t].position.fromArray(motion.hipsLocal, f * 3);
      else if (motion.restPositions) bones[t].position.fromArray(motion.restPositions, 3 * t);
      else bones[t].position.copy(rest[t].p);
    }
    group.updateMatrixWorld(true);
  }

  /** The motion to play (null: the rest pose). Rigs without a mesh are drawn from motion.world. */
  function setMotion(next) {
    motion = next;
    if (!skinned) {
      if (capsules) {
        group.remove(capsules.object);
        capsules.dispose();
        capsules = null;
      }
      if (next) {
        const frames = Float32Array.from(next.world);
        capsules = createCapsuleFigure({ name, color, jointNames, parents, frames, frameCount: next.frames });
        group.add(capsules.object);
      }
    }
    if (!next)
      bones.forEach((b, t) => {
        b.position.copy(rest[t].p);
        b.quaternion.copy(rest[t].q);
      });
    setFrame(current);
  }

  const v = new THREE.Vector3();
  /** The posed joints' screen rectangle in CSS pixels ({ x, y, width, height }), for tools and tests. */
  function screenBox(camera, canvas) {
    let x0 = Infinity,
      y0 = Infinity,
      x1 = -Infinity,
      y1 = -Infinity;
    const w = canvas.clientWidth,
      h = canvas.clientHeight;
    const f = motion ? Math.max(0, Math.min(motion.frames - 1, current | 0)) : 0;
    for (let t = 0; t < J; t++) {
      if (capsules) v.fromArray(motion.world, (f * J + t) * 3);
      else bones[t].getWorldPosition(v);
      v.project(camera);
      const px = (v.x * 0.5 + 0.5) * w,
        py = (0.5 - v.y * 0.5) * h;
      x0 = Math.min(x0, px);
      y0 = Math.min(y0, py);
      x1 = Math.max(x1, px);
      y1 = Math.max(y1, py);
    }
    const pad = 0.12 * Math.max(x1 - x0, y1 - y0);
    return { x: x0 - pad, y: y0 - pad, width: x1 - x0 + 2 * pad, height: y1 - y0 + 2 * pad };
  }

  function bounds(box = new THREE.Box3()) {
    box.makeEmpty();
    if (motion) for (let k = 0; k < motion.frames * J; k++) box.expandByPoint(v.fromArray(motion.world, 3 * k));
    return box;
  }

  function dispose() {
    skinned?.geometry.dispose();
    skinned?.skeleton.dispose();
    capsules?.dispose();
  }

  return {
    object: group,
    setFrame,
    setMotion,
    screenBox,
    bounds,
    dispose,
    hasMesh: !!skinned,
    get playing() {
      return !!motion;
    },
    setVisible(on) {
      group.visible = !!on;
    },
  };
}

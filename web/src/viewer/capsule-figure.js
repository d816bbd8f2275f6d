// One character drawn as shaded capsules, one per bone (an open cylinder plus a sphere at each
// end), all in two InstancedMeshes so a figure costs two draw calls whatever its joint count.
// Input is plain data (no scene model, no React):
//   { name, color, jointNames: string[], parents: ArrayLike<number>,
//     frames: Float64Array(frameCount * J * 3) world positions in metres, frameCount,
//     vertexOf?, stride? }
// or frames as a vertex track (frameCount * stride * 3) with joint j at vertex vertexOf[j]: the
// solver's positions as they stream in, drawn with no copy per streamed piece (a long take's copy
// of every frame would cost the page tens of milliseconds per piece).
import * as THREE from 'three';
import { sharedMaterial } from './shared-materials.js';

const UNIT_CYLINDER = new THREE.CylinderGeometry(1, 1, 1, 24, 1, true);
const UNIT_SPHERE = new THREE.SphereGeometry(1, 24, 16);
const Y = new THREE.Vector3(0, 1, 0);
const MIN_BONE = 0.005; // metres; shorter bones (BVH "HipJoint" stubs) are not drawn

// Capsule radius (metres) by body part. A bone (parent -> child) is the parent's segment
// (LeftForeArm -> LeftHand is the forearm), so it is classified by the parent's name.
const RADII = [
  [/head/, 0.078],
  [/neck/, 0.045],
  [/finger|thumb|index|middle|ring|pinky/, 0.016],
  [/hand|wrist/, 0.03],
  [/toe/, 0.028],
  [/foot|ankle/, 0.038],
  [/upleg|thigh|upperleg/, 0.06],
  [/leg|knee|shin|calf/, 0.047],
  [/forearm|lowerarm|elbow/, 0.035],
  [/arm/, 0.042],
  [/shoulder|clavicle|collar/, 0.04],
  [/hipjoint/, 0.055],
  [/hips|pelvis|spine|back|chest|torso|abdomen|root/, 0.09],
];

export function boneRadius(parentName = '') {
  const n = parentName.toLowerCase();
  for (const [re, r] of RADII) if (re.test(n)) return r;
  return 0.04;
}

/** One white material per opacity, colour per instance: a bone can take its own colour (setJointColors). */
export function figureMaterial(opacity = 1) {
  return sharedMaterial(`capsules ${opacity}`, () => {
    const m = new THREE.MeshStandardMaterial({ color: 0xffffff, roughness: 0.55, metalness: 0.05 });
    if (opacity < 1) Object.assign(m, { transparent: true, opacity, depthWrite: false });
    return m;
  });
}

export function createCapsuleFigure(character, { opacity = 1, castShadow = true, radiusScale = 1 } = {}) {
  const { parents } = character;
  let { frames, frameCount } = character;
  const names = character.jointNames ?? [];
  const J = parents.length;
  let vertexOf = character.vertexOf ?? null,
    stride = character.stride ?? J;
  /** Where joint j of frame f starts in `frames`. */
  const at = (f, j) => (f * stride + (vertexOf ? vertexOf[j] : j)) * 3;

  // Bones: (parent, child) pairs long enough to see (measured on the first frame).
  const bones = [];
  for (let j = 0; j < J; j++) {
    const p = parents[j];
    if (p < 0) continue;
    const dx = frames[at(0, j)] - frames[at(0, p)],
      dy = frames[at(0, j) + 1] - frames[at(0, p) + 1],
      dz = frames[at(0, j) + 2] - frames[at(0, p) + 2];
    if (Math.hypot(dx, dy, dz) < MIN_BONE) continue;
    bones.push({ parent: p, child: j, radius: boneRadius(names[p] ?? '') * radiusScale });
  }

  const color = new THREE.Color(character.color);
  const material = figureMaterial(opacity);
  const cylinders = new THREE.InstancedMesh(UNIT_CYLINDER, material, Math.max(1, bones.length));
  const spheres = new THREE.InstancedMesh(UNIT_SPHERE, material, Math.max(1, 2 * bones.length));
  cylinders.count = bones.length;
  spheres.count = 2 * bones.length;
  for (const m of [cylinders, spheres]) {
    m.castShadow = castShadow;
    m.receiveShadow = opacity >= 1;
    if (opacity < 1) m.renderOrder = 2;
    m.frustumCulled = false; // instances move every frame; the bounding sphere would go stale
    m.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
  }
  const tint = new THREE.Color();
  /** Per joint colours (the bone ending at a joint takes its colour; null: the figure's colour). */
  function setJointColors(colors = null) {
    bones.forEach((bone, i) => {
      const c = colors?.[bone.child];
      tint.set(c ?? color);
      cylinders.setColorAt(i, tint);
      spheres.setColorAt(2 * i, tint);
      spheres.setColorAt(2 * i + 1, tint);
    });
    for (const m of [cylinders, spheres]) if (m.instanceColor) m.instanceColor.needsUpdate = true;
  }
  setJointColors(null);

  const group = new THREE.Group();
  group.name = character.name ?? 'character';
  group.add(cylinders, spheres);

  const a = new THREE.Vector3(),
    b = new THREE.Vector3(),
    mid = new THREE.Vector3();
  const dir = new THREE.Vector3(),
    q = new THREE.Quaternion(),
    s = new THREE.Vector3(),
    m4 = new THREE.Matrix4();
  const noRotation = new THREE.Quaternion();

  let current = 0;
  let pose = null; // one frame's positions (J * 3) drawn instead of the motion: a drag's preview
  function setFrame(frame) {
    current = frame;
    const f = Math.max(0, Math.min(frameCount - 1, frame | 0));
    for (let i = 0; i < bones.length; i++) {
      const { parent, child, radius } = bones[i];
      if (pose) {
        a.fromArray(pose, 3 * parent);
        b.fromArray(pose, 3 * child);
      } else {
        a.fromArray(frames, at(f, parent));
        b.fromArray(frames, at(f, child));
      }
      dir.subVectors(b, a);
      const len = dir.length();
      if (len > 1e-9) q.setFromUnitVectors(Y, dir.multiplyScalar(1 / len));
      else q.identity();
      mid.addVectors(a, b).multiplyScalar(0.5);
      cylinders.setMatrixAt(i, m4.compose(mid, q, s.set(radius, len, radius)));
      s.setScalar(radius);
      spheres.setMatrixAt(2 * i, m4.compose(a, noRotation, s));
      spheres.setMatrixAt(2 * i + 1, m4.compose(b, noRotation, s));
    }
    cylinders.instanceMatrix.needsUpdate = true;
    spheres.instanceMatrix.needsUpdate = true;
  }

  /** New motion for the same skeleton (a re-solve): same bones, new positions (a vertex track with
   *  { vertexOf, stride }, or joint frames without). */
  function setFrames(next, count = frameCount, layout = {}) {
    frames = next;
    frameCount = count;
    vertexOf = layout.vertexOf ?? null;
    stride = layout.stride ?? J;
    setFrame(current);
  }

  /** World position of joint j as drawn now (the preview pose, if any). */
  function jointAt(j, out = new THREE.Vector3()) {
    if (pose) return out.fromArray(pose, 3 * j);
    return motionJointAt(j, out);
  }

  /** World position of joint j in the motion's frame shown now (whatever the preview). */
  function motionJointAt(j, out = new THREE.Vector3()) {
    const f = Math.max(0, Math.min(frameCount - 1, current | 0));
    return out.fromArray(frames, at(f, j));
  }

  /** The motion's positions (J * 3) of the frame shown now, a copy. */
  function framePositions() {
    const f = Math.max(0, Math.min(frameCount - 1, current | 0));
    const out = new Float64Array(J * 3);
    for (let j = 0; j < J; j++) for (let d = 0; d < 3; d++) out[3 * j + d] = frames[at(f, j) + d];
    return out;
  }

  /** Draw this pose (J * 3 positions) instead of the motion, or the motion again (null). */
  function setPose(next) {
    pose = next;
    setFrame(current);
  }

  /** Box3 of every joint over every frame. */
  function bounds(box = new THREE.Box3()) {
    box.makeEmpty();
    const v = new THREE.Vector3();
    for (let f = 0; f < frameCount; f++) for (let j = 0; j < J; j++) box.expandByPoint(v.fromArray(frames, at(f, j)));
    return box;
  }

  /** Mean joint position in one frame. */
  function centroidAt(frame, out = new THREE.Vector3()) {
    const f = Math.max(0, Math.min(frameCount - 1, frame | 0));
    out.set(0, 0, 0);
    for (let j = 0; j < J; j++)
      ((out.x += frames[at(f, j)]), (out.y += frames[at(f, j) + 1]), (out.z += frames[at(f, j) + 2]));
    return out.multiplyScalar(1 / Math.max(1, J));
  }

  function dispose() {
    cylinders.dispose();
    spheres.dispose();
  }

  setFrame(0);
  return {
    object: group,
    setFrame,
    setFrames,
    setJointColors,
    jointAt,
    motionJointAt,
    framePositions,
    setPose,
    get posed() {
      return pose !== null;
    },
    jointName: (j) => names[j] ?? `joint ${j}`,
    parents,
    bounds,
    centroidAt,
    dispose,
    boneCount: bones.length,
    jointCount: J,
    setVisible(on) {
      group.visible = !!on;
    },
  };
}

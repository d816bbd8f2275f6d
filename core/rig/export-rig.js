// The motion on the user's rig as files: BVH in the rig's hierarchy and joint names
// (../formats/bvh.js writeBVH on a Character built for the rig) and GLB with the rig's mesh,
// skin and the animation (three's GLTFExporter on a three Scene built from the Rig). In Node,
// import './node-file-reader.js' first (GLTFExporter reads its Blobs with FileReader).

import * as THREE from 'three';
import { GLTFExporter } from 'three/addons/exporters/GLTFExporter.js';
import { matrixToEuler, mul3 } from '../scene/rotation.js';
import { quatToMatrix, rigRestPose, transpose3, apply3 } from './rig.js';

const CM = 0.01; // BVH files are written in centimetres (what Blender and MotionBuilder expect)

/** World rotations (9 per joint) of one frame of rigMotion's local quaternions. */
function worldRotations(rig, quaternions, f) {
  const J = rig.joints.length,
    W = new Float64Array(9 * J);
  rig.joints.forEach((j, t) => {
    const L = quatToMatrix(quaternions.subarray((f * J + t) * 4, (f * J + t) * 4 + 4));
    W.set(j.parent < 0 ? L : mul3(W.subarray(9 * j.parent, 9 * j.parent + 9), L), 9 * t);
  });
  return W;
}

/**
 * rigCharacter(rig, motion, { fps, name }) -> a scene Character (BVH semantics) of the rig: one
 * JOINT per rig joint (an End Site for each leaf; a BVH rig's End Sites stay End Sites), offsets
 * from the rest pose in centimetres,
 * joint frames world-aligned at rest (BVH has no rest orientation), ZYX rotation channels, and
 * position channels on the roots and on the joint whose translation is animated (the hips).
 */
export function rigCharacter(rig, motion, { fps, name = rig.name, animated = [] } = {}) {
  const rest = rigRestPose(rig),
    J = rig.joints.length;
  const kids = rig.joints.map(() => []);
  rig.joints.forEach((j, t) => {
    if (j.parent >= 0) kids[j.parent].push(t);
  });
  const joints = [],
    index = new Int32Array(J);
  let channels = 0;
  const moving = new Set(animated);
  const visit = (t, parent) => {
    const j = rig.joints[t];
    const offset =
      j.parent < 0
        ? [...rest.positions.subarray(3 * t, 3 * t + 3)].map((v) => v / CM)
        : [0, 1, 2].map((k) => (rest.positions[3 * t + k] - rest.positions[3 * j.parent + k]) / CM);
    if (j.isEndSite && parent >= 0 && !kids[t].length) {
      // a BVH rig's End Site stays one
      joints.push({ name: j.name, parent, offset, channels: [], channelOffset: channels, isEndSite: true });
      return;
    }
    const ch = j.parent < 0 || moving.has(t) ? ['Xposition', 'Yposition', 'Zposition'] : [];
    ch.push('Zrotation', 'Yrotation', 'Xrotation');
    index[t] = joints.length;
    joints.push({ name: j.name, parent, offset, channels: ch, channelOffset: channels, isEndSite: false, rig: t });
    channels += ch.length;
    const me = index[t];
    for (const c of kids[t]) visit(c, me);
    if (!kids[t].length) {
      const len = Math.hypot(...offset);
      const tip = len > 1e-6 ? offset.map((v) => v * 0.5) : [0, 1, 0];
      joints.push({
        name: `${j.name}_End`,
        parent: me,
        offset: tip,
        channels: [],
        channelOffset: channels,
        isEndSite: true,
      });
    }
  };
  rig.joints.forEach((j, t) => {
    if (j.parent < 0) visit(t, -1);
  });
  const out = new Float64Array(motion.frames * channels);
  const Q = rig.joints.map((_, t) => rest.rotations.subarray(9 * t, 9 * t + 9));
  for (let f = 0; f < motion.frames; f++) {
    const W = worldRotations(rig, motion.quaternions, f);
    const D = rig.joints.map((_, t) => mul3(W.subarray(9 * t, 9 * t + 9), transpose3(Q[t]))); // world turn from rest
    for (const bj of joints) {
      if (bj.isEndSite) continue;
      const t = bj.rig,
        p = rig.joints[t].parent;
      const local = p < 0 ? D[t] : mul3(transpose3(D[p]), D[t]);
      const [z, y, x] = matrixToEuler(local, 'ZYX');
      const row = f * channels + bj.channelOffset;
      let k = 0;
      if (bj.channels.length === 6) {
        const w = motion.world.subarray((f * J + t) * 3, (f * J + t) * 3 + 3);
        const fromParent = [0, 1, 2].map((i) => w[i] - motion.world[(f * J + p) * 3 + i]);
        const rel = p < 0 ? [...w] : apply3(transpose3(D[p]), fromParent);
        for (; k < 3; k++) out[row + k] = rel[k] / CM - bj.offset[k];
      }
      out[row + k] = z;
      out[row + k + 1] = y;
      out[row + k + 2] = x;
    }
  }
  for (const j of joints) delete j.rig;
  return {
    name,
    source: { file: `${name}.bvh`, format: 'bvh' },
    unitMeters: CM,
    frameTime: 1 / fps,
    frameCount: motion.frames,
    channelCount: channels,
    joints,
    motion: out,
    restFrame: null,
  };
}

/** A three.js Scene of the rig in its rest pose: bones, and a SkinnedMesh when the rig has a mesh. */
export function rigScene(rig) {
  const scene = new THREE.Scene();
  const bones = rig.joints.map((j) => {
    const b = new THREE.Bone();
    b.name = j.name;
    b.position.fromArray(j.restLocal.position);
    b.quaternion.fromArray(j.restLocal.quaternion);
    return b;
  });
  rig.joints.forEach((j, t) => (j.parent < 0 ? scene.add(bones[t]) : bones[j.parent].add(bones[t])));
  if (rig.mesh) {
    const m = rig.mesh,
      g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(Float32Array.from(m.positions), 3));
    if (m.normals) g.setAttribute('normal', new THREE.BufferAttribute(Float32Array.from(m.normals), 3));
    g.setAttribute('skinIndex', new THREE.Uint16BufferAttribute(Uint16Array.from(m.skinIndex), 4));
    g.setAttribute('skinWeight', new THREE.BufferAttribute(Float32Array.from(m.skinWeight), 4));
    g.setIndex(new THREE.BufferAttribute(Uint32Array.from(m.indices), 1));
    const mesh = new THREE.SkinnedMesh(g, new THREE.MeshStandardMaterial({ color: 0x9aa7b8 }));
    mesh.name = `${rig.name}-body`;
    const inverses = rig.joints.map((_, t) => new THREE.Matrix4().fromArray(m.inverseBind, 16 * t));
    scene.updateMatrixWorld(true);
    mesh.bind(new THREE.Skeleton(bones, inverses), new THREE.Matrix4());
    scene.add(mesh);
  }
  return { scene, bones };
}

/** The rig's motion as a three AnimationClip (tracks by bone uuid: rig names may hold ':' or '.'). */
export function rigClip(rig, bones, motion, { fps, name = 'retarget', hips }) {
  const J = rig.joints.length,
    times = Float32Array.from({ length: motion.frames }, (_, f) => f / fps);
  const tracks = bones.map((b, t) => {
    const v = new Float32Array(motion.frames * 4);
    for (let f = 0; f < motion.frames; f++) {
      v.set(motion.quaternions.subarray((f * J + t) * 4, (f * J + t) * 4 + 4), f * 4);
    }
    return new THREE.QuaternionKeyframeTrack(`${b.uuid}.quaternion`, times, v);
  });
  if (hips >= 0) {
    const hipsTrack = `${bones[hips].uuid}.position`;
    tracks.push(new THREE.VectorKeyframeTrack(hipsTrack, times, Float32Array.from(motion.hipsLocal)));
  }
  return new THREE.AnimationClip(name, -1, tracks);
}

/** GLB bytes (Uint8Array) of the rig, its mesh and skin, and the motion. */
export async function rigGLB(rig, motion, { fps, hips, name }) {
  const { scene, bones } = rigScene(rig);
  const clip = rigClip(rig, bones, motion, { fps, hips, name });
  const out = await new GLTFExporter().parseAsync(scene, { binary: true, animations: [clip] });
  return new Uint8Array(out);
}

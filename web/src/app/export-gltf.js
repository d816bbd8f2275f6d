// The retargeted result -> one glTF (binary .glb) of the whole scene: per character a joint
// hierarchy (nodes named "<character>-<joint>") with a small capsule mesh on every bone, and
// one animation clip with the root translation and every joint's rotation at the solver's
// frame rate. Uses three.js's GLTFExporter.
import * as THREE from 'three';
import { GLTFExporter } from 'three/examples/jsm/exporters/GLTFExporter.js';
import { jointLocalTransform } from '../../../core/scene/fk.js';
import { characterColor } from './colors.js';
import { download, exportName, sceneStem } from './download.js';
import { addPropNodes } from './export-props-gltf.js';

const m3 = new THREE.Matrix4();
// Animation tracks address nodes by name; three's PropertyBinding reserves [ ] . : /
const nodeName = (s) => String(s).replace(/[^\w-]+/g, '_');

function localQuaternion(R, q) {
  m3.set(R[0], R[1], R[2], 0, R[3], R[4], R[5], 0, R[6], R[7], R[8], 0, 0, 0, 0, 1);
  return q.setFromRotationMatrix(m3);
}

function characterNodes(ch, index, tracks) {
  const s = ch.unitMeters;
  const prefix = nodeName(ch.name);
  const material = new THREE.MeshStandardMaterial({ color: characterColor(index), roughness: 0.6 });
  const nodes = ch.joints.map((j) => {
    const o = new THREE.Object3D();
    o.name = `${prefix}-${nodeName(j.name)}`;
    o.position.set(j.offset[0] * s, j.offset[1] * s, j.offset[2] * s);
    return o;
  });
  const roots = [];
  ch.joints.forEach((j, i) => {
    if (j.parent >= 0) {
      nodes[j.parent].add(nodes[i]);
      const len = Math.hypot(...j.offset) * s;
      if (len > 0.005) {
        const bone = new THREE.Mesh(new THREE.CylinderGeometry(0.03, 0.03, len, 10), material);
        bone.name = `${prefix}-${nodeName(j.name)}-bone`;
        const dir = new THREE.Vector3(...j.offset).normalize();
        bone.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), dir);
        bone.position.copy(dir).multiplyScalar(len / 2);
        nodes[j.parent].add(bone);
      }
    } else roots.push(nodes[i]);
  });

  const F = ch.frameCount,
    C = ch.channelCount;
  const times = Float32Array.from({ length: F }, (_, f) => f * ch.frameTime);
  const R = new Float64Array(9),
    t = new Float64Array(3),
    q = new THREE.Quaternion();
  ch.joints.forEach((j, i) => {
    if (j.isEndSite || !j.channels.length) return;
    const quats = new Float32Array(4 * F);
    const hasPos = j.channels.some((c) => c.endsWith('position'));
    const pos = hasPos ? new Float32Array(3 * F) : null;
    for (let f = 0; f < F; f++) {
      jointLocalTransform(j, ch.motion.subarray(f * C, (f + 1) * C), R, t);
      localQuaternion(R, q).toArray(quats, 4 * f);
      if (pos) {
        pos[3 * f] = t[0] * s;
        pos[3 * f + 1] = t[1] * s;
        pos[3 * f + 2] = t[2] * s;
      }
    }
    tracks.push(new THREE.QuaternionKeyframeTrack(`${nodes[i].name}.quaternion`, times, quats));
    if (pos) tracks.push(new THREE.VectorKeyframeTrack(`${nodes[i].name}.position`, times, pos));
  });
  const group = new THREE.Group();
  group.name = prefix;
  group.add(...roots);
  return group;
}

/** retargeted: { characters } (export-bvh.js retargetedScene) -> ArrayBuffer (.glb) */
export async function sceneToGLB(retargeted, name = 'duet') {
  const root = new THREE.Scene();
  root.name = name;
  const tracks = [];
  retargeted.characters.forEach((ch, i) => root.add(characterNodes(ch, i, tracks)));
  addPropNodes(root, retargeted.props, retargeted.propFrameTime, tracks); // issue 18
  const duration = Math.max(...retargeted.characters.map((c) => c.frameCount * c.frameTime));
  const clip = new THREE.AnimationClip('retargeted', duration, tracks);
  return new GLTFExporter().parseAsync(root, { binary: true, animations: [clip], onlyVisible: false });
}

/** Downloads the scene as <scene>_retargeted.glb (named after the scene's title); returns the name. */
export async function exportGLTF(retargeted, sceneTitle = 'duet-scene') {
  const stem = sceneStem(sceneTitle);
  const glb = await sceneToGLB(retargeted, stem);
  const name = exportName(stem, 'glb');
  download(name, glb, 'model/gltf-binary');
  return name;
}

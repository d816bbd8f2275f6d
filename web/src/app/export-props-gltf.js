// The props in the glTF export: one node per prop (its box as a mesh) with a translation and a
// rotation track at the export frames, beside the characters (export-gltf.js).
import * as THREE from 'three';

const m4 = new THREE.Matrix4();

/** props: [{ prop, poses }] (core/solver/export-props.js exportedProps); adds nodes to root, tracks to tracks. */
export function addPropNodes(root, props, frameTime, tracks) {
  for (const { prop, poses } of props ?? []) {
    const size = [0, 1, 2].map((k) => prop.box.max[k] - prop.box.min[k]);
    const geometry = new THREE.BoxGeometry(...size);
    geometry.translate(...[0, 1, 2].map((k) => 0.5 * (prop.box.min[k] + prop.box.max[k])));
    const mesh = new THREE.Mesh(
      geometry,
      new THREE.MeshStandardMaterial({ color: prop.kind === 'fixed' ? '#8a94a6' : '#c98a3d' }),
    );
    mesh.name = `prop-${String(prop.name).replace(/[^\w-]+/g, '_')}`;
    const frames = poses.length / 12;
    const times = Float32Array.from({ length: frames }, (_, f) => f * frameTime);
    const pos = new Float32Array(3 * frames),
      quat = new Float32Array(4 * frames);
    const q = new THREE.Quaternion();
    for (let f = 0; f < frames; f++) {
      const p = poses.subarray(f * 12, f * 12 + 12);
      m4.set(p[0], p[1], p[2], 0, p[3], p[4], p[5], 0, p[6], p[7], p[8], 0, 0, 0, 0, 1);
      q.setFromRotationMatrix(m4).toArray(quat, 4 * f);
      pos.set(p.subarray(9, 12), 3 * f);
    }
    mesh.position.fromArray(pos, 0);
    mesh.quaternion.fromArray(quat, 0);
    if (frames > 1) {
      tracks.push(new THREE.VectorKeyframeTrack(`${mesh.name}.position`, times, pos));
      tracks.push(new THREE.QuaternionKeyframeTrack(`${mesh.name}.quaternion`, times, quat));
    }
    root.add(mesh);
  }
}

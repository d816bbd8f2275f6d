// The scene's props as translucent boxes that follow their pose per solver frame (issue 18).
//   const props = createPropMeshes(); scene.add(props.object);
//   props.setProps([{ name, box: { min, max }, poses: Float64Array(frames * 12), kind }]); props.setFrame(f)
//   props.drawn() -> [{ name, kind, box, matrix }]: what is drawn now (matrix: the mesh's 4x4, column-major)
// poses: R (row-major 3x3) then t per frame, metres (core/scene/prop.js), as solved or as read.
import * as THREE from 'three';
import { sharedMaterial } from './shared-materials.js';

const COLORS = { moving: '#c98a3d', fixed: '#8a94a6' };

export function createPropMeshes() {
  const object = new THREE.Group();
  object.name = 'props';
  let items = [];
  const m4 = new THREE.Matrix4();
  const clear = () => {
    for (const it of items) {
      object.remove(it.mesh);
      it.mesh.geometry.dispose();
    }
    items = [];
  };
  return {
    object,
    get count() {
      return items.length;
    },
    setProps(list) {
      clear();
      items = (list ?? []).map((p) => {
        const size = [0, 1, 2].map((k) => Math.max(1e-3, p.box.max[k] - p.box.min[k]));
        const geometry = new THREE.BoxGeometry(...size);
        geometry.translate(...[0, 1, 2].map((k) => 0.5 * (p.box.min[k] + p.box.max[k])));
        const color = COLORS[p.kind] ?? COLORS.moving;
        const material = sharedMaterial(`prop ${color}`, () => {
          return new THREE.MeshStandardMaterial({ color, roughness: 0.7, transparent: true, opacity: 0.8 });
        });
        const mesh = new THREE.Mesh(geometry, material);
        mesh.name = `prop-${p.name}`;
        mesh.castShadow = true;
        mesh.matrixAutoUpdate = false;
        object.add(mesh);
        return { mesh, name: p.name, kind: p.kind, box: p.box, poses: p.poses, frames: p.poses.length / 12 };
      });
    },
    setFrame(frame) {
      for (const it of items) {
        const f = Math.min(it.frames - 1, Math.max(0, Math.round(frame))) * 12,
          q = it.poses;
        m4.set(
          q[f],
          q[f + 1],
          q[f + 2],
          q[f + 9],
          q[f + 3],
          q[f + 4],
          q[f + 5],
          q[f + 10],
          q[f + 6],
          q[f + 7],
          q[f + 8],
          q[f + 11],
          0,
          0,
          0,
          1,
        );
        it.mesh.matrix.copy(m4);
        it.mesh.matrixWorldNeedsUpdate = true;
      }
    },
    drawn() {
      return items.map((it) => ({ name: it.name, kind: it.kind, box: it.box, matrix: [...it.mesh.matrix.elements] }));
    },
    dispose: clear,
  };
}

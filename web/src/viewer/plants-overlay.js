// Planted feet: a flat ring on the floor under every foot vertex that the solver holds in
// place at this frame (report.plants: [vertex, first, last] in solver frames).
import * as THREE from 'three';
import { trackOverlay } from './track-overlay.js';

const RING = new THREE.RingGeometry(0.05, 0.075, 28).rotateX(-Math.PI / 2);
const MAX = 64;

export function createPlantsOverlay() {
  const material = new THREE.MeshBasicMaterial({
    color: 0x7dffb0,
    transparent: true,
    opacity: 0.9,
    depthWrite: false,
    side: THREE.DoubleSide,
  });
  const rings = new THREE.InstancedMesh(RING, material, MAX);
  rings.count = 0;
  rings.frustumCulled = false;
  rings.renderOrder = 4;
  rings.visible = false;
  let plants = [],
    shown = 0;
  const m4 = new THREE.Matrix4(),
    v = new THREE.Vector3();

  const { at, update, handle } = trackOverlay(rings, (p) => {
    shown = 0;
    if (p) {
      for (const [vertex, first, last] of plants) {
        if (at.frame < first || at.frame > last || shown >= MAX || vertex >= at.track.count) continue;
        v.set(p[3 * vertex], at.floorY + 0.004, p[3 * vertex + 2]);
        rings.setMatrixAt(shown++, m4.makeTranslation(v.x, v.y, v.z));
      }
    }
    rings.count = shown;
    rings.instanceMatrix.needsUpdate = true;
  });

  return handle({
    count: () => shown,
    setPlants(list) {
      plants = list ?? [];
      update();
    },
    dispose() {
      rings.dispose();
      material.dispose();
    },
  });
}

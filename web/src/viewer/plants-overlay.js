// Planted feet: a flat ring on the floor under every foot vertex that the solver holds in
// place at this frame (report.plants: [vertex, first, last] in solver frames).
import * as THREE from 'three';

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
  let track = null,
    plants = [],
    frame = 0,
    floorY = 0,
    scratch = new Float64Array(0),
    shown = 0;
  const m4 = new THREE.Matrix4(),
    v = new THREE.Vector3();

  function update() {
    shown = 0;
    if (track && rings.visible) {
      if (scratch.length !== 3 * track.count) scratch = new Float64Array(3 * track.count);
      const p = track.positionsAt(frame, scratch);
      for (const [vertex, first, last] of plants) {
        if (frame < first || frame > last || shown >= MAX || vertex >= track.count) continue;
        v.set(p[3 * vertex], floorY + 0.004, p[3 * vertex + 2]);
        rings.setMatrixAt(shown++, m4.makeTranslation(v.x, v.y, v.z));
      }
    }
    rings.count = shown;
    rings.instanceMatrix.needsUpdate = true;
  }

  return {
    object: rings,
    setTrack(t, floor = 0) {
      track = t;
      floorY = floor;
      update();
    },
    setPlants(list) {
      plants = list ?? [];
      update();
    },
    setFrame(f) {
      frame = f;
      update();
    },
    setVisible(on) {
      rings.visible = !!on;
      update();
    },
    get count() {
      return rings.visible ? shown : 0;
    },
    dispose() {
      rings.dispose();
      material.dispose();
    },
  };
}

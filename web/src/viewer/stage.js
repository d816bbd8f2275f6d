// The stage every clip is drawn on: background, fog, lights with soft shadows, ground and grid.
// Knows nothing about characters; `fitTo(bounds)` moves the shadow camera and the grid so they
// cover whatever is on stage.
import * as THREE from 'three';

export const STAGE_COLORS = {
  background: 0x15181e,
  ground: 0x1c2027,
  gridMajor: 0x3a414d,
  gridMinor: 0x262b33,
};

export function createStage(scene) {
  scene.background = new THREE.Color(STAGE_COLORS.background);
  scene.fog = new THREE.Fog(STAGE_COLORS.background, 12, 40);

  const hemi = new THREE.HemisphereLight(0xdfe8ff, 0x30281f, 1.1);
  scene.add(hemi);

  const key = new THREE.DirectionalLight(0xfff4e6, 2.4);
  key.position.set(3, 6, 4);
  key.castShadow = true;
  key.shadow.mapSize.set(2048, 2048);
  key.shadow.bias = -0.0004;
  key.shadow.normalBias = 0.02;
  key.shadow.radius = 4;
  scene.add(key, key.target);

  const rim = new THREE.DirectionalLight(0x9fc4ff, 0.8);
  rim.position.set(-4, 3, -5);
  scene.add(rim);

  const ground = new THREE.Mesh(
    new THREE.CircleGeometry(60, 64),
    new THREE.MeshStandardMaterial({ color: STAGE_COLORS.ground, roughness: 0.95, metalness: 0 }),
  );
  ground.rotation.x = -Math.PI / 2;
  ground.receiveShadow = true;
  scene.add(ground);

  // 1 m major cells, 20 cm minor cells; both slightly above the ground to avoid z-fighting.
  const gridMinor = new THREE.GridHelper(40, 200, STAGE_COLORS.gridMinor, STAGE_COLORS.gridMinor);
  gridMinor.position.y = 0.001;
  const gridMajor = new THREE.GridHelper(40, 40, STAGE_COLORS.gridMajor, STAGE_COLORS.gridMajor);
  gridMajor.position.y = 0.002;
  for (const g of [gridMinor, gridMajor]) {
    g.material.transparent = true;
    g.material.opacity = 0.9;
    g.material.depthWrite = false;
  }
  scene.add(gridMinor, gridMajor);

  const lightDir = key.position.clone().normalize();

  /** Aim the key light's shadow camera at a box in world space (THREE.Box3). */
  function fitTo(box) {
    const center = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    const radius = Math.max(1, 0.5 * size.length());
    key.target.position.copy(center);
    key.position.copy(center).addScaledVector(lightDir, radius * 3);
    const cam = key.shadow.camera;
    cam.left = -radius; cam.right = radius; cam.top = radius; cam.bottom = -radius;
    cam.near = 0.1; cam.far = radius * 6;
    cam.updateProjectionMatrix();
    const gx = Math.round(center.x), gz = Math.round(center.z);
    gridMinor.position.x = gridMajor.position.x = gx;
    gridMinor.position.z = gridMajor.position.z = gz;
    ground.position.x = gx; ground.position.z = gz;
  }

  function dispose() {
    ground.geometry.dispose(); ground.material.dispose();
    for (const g of [gridMinor, gridMajor]) { g.geometry.dispose(); g.material.dispose(); }
    key.shadow.map?.dispose();
  }

  return { fitTo, dispose };
}

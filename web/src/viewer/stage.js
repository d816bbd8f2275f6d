// The stage every clip is drawn on: background, fog, lights with soft shadows, ground and grid.
// Knows nothing about characters; `fitTo(bounds)` moves the shadow camera and the grid so they
// cover whatever is on stage.
import * as THREE from 'three';

export const STAGE_COLORS = {
  background: 0x15181e,
  ground: 0x1d2128,
  gridMajor: 0x3e4654,
  gridMinor: 0x2a2f38,
};

export function createStage(scene) {
  scene.background = new THREE.Color(STAGE_COLORS.background);
  scene.fog = new THREE.Fog(STAGE_COLORS.background, 12, 40);

  const hemi = new THREE.HemisphereLight(0xdfe8ff, 0x30281f, 1.1);
  scene.add(hemi);

  const key = new THREE.DirectionalLight(0xfff4e6, 2.4);
  key.position.set(3, 6, 4);
  key.castShadow = true;
  key.shadow.mapSize.set(1024, 1024);
  key.shadow.bias = -0.0004;
  key.shadow.normalBias = 0.02;
  key.shadow.radius = 4;
  scene.add(key, key.target);

  const rim = new THREE.DirectionalLight(0x9fc4ff, 0.8);
  rim.position.set(-4, 3, -5);
  scene.add(rim);

  // The ground carries its grid as a texture (1 m cells, 20 cm subdivisions): it receives
  // shadows, fades into the fog and has no long GL lines (SwiftShader drops lines that cross
  // the camera plane).
  const GROUND_RADIUS = 60;
  const gridTexture = makeGridTexture();
  gridTexture.repeat.set(2 * GROUND_RADIUS, 2 * GROUND_RADIUS);
  const ground = new THREE.Mesh(
    new THREE.CircleGeometry(GROUND_RADIUS, 96),
    new THREE.MeshStandardMaterial({ color: 0xffffff, map: gridTexture, roughness: 0.95, metalness: 0 }),
  );
  ground.rotation.x = -Math.PI / 2;
  ground.receiveShadow = true;
  scene.add(ground);

  const lightDir = key.position.clone().normalize();
  const rimDir = rim.position.clone().normalize();

  /**
   * Light a box in world space (THREE.Box3) as seen from `toCamera` (unit vector from the box
   * towards the camera): the key light comes from above, 40 degrees to the camera's right, so
   * the lit side faces the viewer and the shadows fall away; the rim light from behind.
   */
  function fitTo(box, toCamera = null) {
    const center = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    const radius = Math.max(1, 0.5 * size.length());
    if (toCamera) {
      const flat = new THREE.Vector3(toCamera.x, 0, toCamera.z);
      if (flat.lengthSq() < 1e-6) flat.set(0, 0, 1);
      flat.normalize().applyAxisAngle(new THREE.Vector3(0, 1, 0), THREE.MathUtils.degToRad(40));
      const up = Math.sin(THREE.MathUtils.degToRad(55)),
        out = Math.cos(THREE.MathUtils.degToRad(55));
      lightDir.set(flat.x * out, up, flat.z * out);
      rimDir.set(-flat.x * 0.8, 0.45, -flat.z * 0.8).normalize();
    }
    rim.position.copy(center).addScaledVector(rimDir, radius * 3);
    key.target.position.copy(center);
    key.position.copy(center).addScaledVector(lightDir, radius * 3);
    const cam = key.shadow.camera;
    cam.left = -radius;
    cam.right = radius;
    cam.top = radius;
    cam.bottom = -radius;
    cam.near = 0.1;
    cam.far = radius * 6;
    cam.updateProjectionMatrix();
    // Whole metres keep the 1 m texture cells on whole-metre world coordinates.
    ground.position.x = Math.round(center.x);
    ground.position.z = Math.round(center.z);
  }

  function dispose() {
    ground.geometry.dispose();
    ground.material.dispose();
    gridTexture.dispose();
    key.shadow.map?.dispose();
  }

  return {
    fitTo,
    /** Sharper grid at grazing angles (call once the renderer is known). */
    setMaxAnisotropy(n) {
      gridTexture.anisotropy = Math.min(8, n);
      gridTexture.needsUpdate = true;
    },
    dispose,
  };
}

function hex(c) {
  return `#${c.toString(16).padStart(6, '0')}`;
}

/** One 1 m grid cell: ground colour, minor lines every 20 cm, a major line on the border. */
function makeGridTexture() {
  const size = 500;
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = size;
  const g = canvas.getContext('2d');
  g.fillStyle = hex(STAGE_COLORS.ground);
  g.fillRect(0, 0, size, size);
  g.fillStyle = hex(STAGE_COLORS.gridMinor);
  for (let k = 1; k < 5; k++) {
    g.fillRect(k * 100 - 1, 0, 2, size);
    g.fillRect(0, k * 100 - 1, size, 2);
  }
  g.fillStyle = hex(STAGE_COLORS.gridMajor);
  g.fillRect(0, 0, 3, size);
  g.fillRect(size - 3, 0, 3, size);
  g.fillRect(0, 0, size, 3);
  g.fillRect(0, size - 3, size, 3);
  const texture = new THREE.CanvasTexture(canvas);
  texture.colorSpace = THREE.SRGBColorSpace;
  texture.wrapS = texture.wrapT = THREE.RepeatWrapping;
  texture.anisotropy = 8;
  return texture;
}

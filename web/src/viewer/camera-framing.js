// Where the camera goes for a clip: a three-quarter view across the line between the first two
// characters (as they stand in the first frame), far enough that everything the clip ever
// covers fits; the stage's lights and shadow camera follow.
import * as THREE from 'three';

export function frameCameraOn({ box, figures, camera, controls, stage, fog }) {
  let side = new THREE.Vector3(1, 0, 0);
  if (figures.length >= 2) {
    const axis = figures[1].centroidAt(0).sub(figures[0].centroidAt(0)).setY(0);
    if (axis.lengthSq() > 1e-4) side = axis.normalize();
  }
  // Horizontal normal to the pair axis (so neither hides the other), turned a little.
  const toCamera = new THREE.Vector3(-side.z, 0, side.x).applyAxisAngle(
    new THREE.Vector3(0, 1, 0),
    THREE.MathUtils.degToRad(25),
  );
  const elevation = THREE.MathUtils.degToRad(14);
  toCamera.multiplyScalar(Math.cos(elevation)).setY(Math.sin(elevation)).normalize();

  stage.fitTo(box, toCamera);
  const target = box.getCenter(new THREE.Vector3());
  const forward = toCamera.clone().negate();
  const right = new THREE.Vector3().crossVectors(forward, camera.up).normalize();
  const up = new THREE.Vector3().crossVectors(right, forward);
  const tanV = Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2);
  const tanH = tanV * camera.aspect;
  const margin = 1.12;
  let dist = 0.5;
  const corner = new THREE.Vector3();
  for (let k = 0; k < 8; k++) {
    corner.set(k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y, k & 4 ? box.max.z : box.min.z).sub(target);
    const x = Math.abs(corner.dot(right)) * margin,
      y = Math.abs(corner.dot(up)) * margin,
      z = corner.dot(forward);
    dist = Math.max(dist, x / tanH - z, y / tanV - z);
  }
  camera.position.copy(target).addScaledVector(toCamera, dist);
  controls.target.copy(target);
  camera.near = Math.max(0.01, dist / 100);
  camera.far = dist * 20;
  camera.updateProjectionMatrix();
  fog.near = dist * 1.2;
  fog.far = dist * 4.5;
  controls.update();
}

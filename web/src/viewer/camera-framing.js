// Where the camera goes for a clip: a three-quarter view across the line between the first two
// characters (as they stand in the first frame), far enough that everything the clip ever
// covers fits; the stage's lights and shadow camera follow. F (frameSphereOn) frames the selection.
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

const SELECTION_RADIUS_M = 0.45; // what F frames around a joint: about a forearm and hand on each side

/**
 * What F frames: the selected joint ({ character, joint }) as drawn now, with a limb's reach
 * around it; else every joint of every character drawn now. -> { centre, radius } or null.
 */
export function selectionSphere(figures, selection) {
  const fig = selection ? figures[selection.character] : null;
  if (fig && selection.joint < fig.jointCount)
    return { centre: fig.jointAt(selection.joint), radius: SELECTION_RADIUS_M };
  const box = new THREE.Box3();
  for (const f of figures) for (let j = 0; j < f.jointCount; j++) box.expandByPoint(f.jointAt(j));
  if (box.isEmpty()) return null;
  const radius = Math.max(SELECTION_RADIUS_M, box.getSize(new THREE.Vector3()).length() / 2);
  return { centre: box.getCenter(new THREE.Vector3()), radius };
}

/**
 * "F": the camera keeps its direction and turns on `centre`, at the distance where a sphere of
 * `radius` (metres) around it just fits the narrower field of view (the fog and clip planes keep
 * the ones the clip's framing set; nearer only shows more).
 */
export function frameSphereOn({ centre, radius, camera, controls }) {
  const toCamera = camera.position.clone().sub(controls.target);
  if (toCamera.lengthSq() < 1e-12) toCamera.set(0, 0, 1);
  toCamera.normalize();
  const halfV = THREE.MathUtils.degToRad(camera.fov) / 2;
  const halfH = Math.atan(Math.tan(halfV) * camera.aspect);
  const dist = Math.min(
    controls.maxDistance,
    Math.max(controls.minDistance, (radius * 1.1) / Math.sin(Math.min(halfV, halfH))),
  );
  controls.target.copy(centre);
  camera.position.copy(centre).addScaledVector(toCamera, dist);
  camera.near = Math.min(camera.near, Math.max(0.01, dist / 100));
  camera.updateProjectionMatrix();
  controls.update();
}

/** The mean of the figures' centroids at a frame, on the floor (y = 0), metres; null with no figure. */
export function figuresCentre(figures, frame) {
  if (!figures.length) return null;
  const c = new THREE.Vector3(),
    t = new THREE.Vector3();
  for (const f of figures) c.add(f.centroidAt(frame, t));
  return c.multiplyScalar(1 / figures.length).setY(0);
}

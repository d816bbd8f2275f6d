// The viewer's orbit camera: damped, kept above the floor, 0.5 to 40 m from what it turns about
// (first the pair's middle at standing height). onChange: the view moved (render again); onStart:
// the user took the camera (the viewer stops re-framing the characters on a resize).
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export function createOrbitControls(camera, canvas, { onChange, onStart }) {
  const controls = new OrbitControls(camera, canvas);
  controls.enableDamping = true;
  controls.dampingFactor = 0.12;
  controls.maxPolarAngle = Math.PI * 0.495;
  controls.minDistance = 0.5;
  controls.maxDistance = 40;
  controls.target.set(0, 0.9, 0);
  controls.addEventListener('change', onChange);
  controls.addEventListener('start', onStart);
  return controls;
}

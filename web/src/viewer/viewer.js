// The three.js viewer: a canvas, a stage, one capsule figure per character, the interaction
// mesh overlay and an orbit camera. It knows nothing about React or the scene model; callers
// hand it plain arrays (see capsule-figure.js and mesh-overlay.js) and push state one way:
//   const viewer = createViewer(canvas);
//   viewer.setCharacters([{ name, color, jointNames, parents, frames, frameCount }]);
//   viewer.setFrame(f);
//   viewer.setMeshVertices({ count, characterOf, positionsAt }); viewer.setMeshEdges(edges);
// It renders on demand (after a change or while the camera is moving), not in a busy loop.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { createStage } from './stage.js';
import { createCapsuleFigure } from './capsule-figure.js';
import { createMeshOverlay } from './mesh-overlay.js';

export function createViewer(canvas, { onRender } = {}) {
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, powerPreference: 'high-performance' });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = THREE.PCFShadowMap;
  renderer.toneMapping = THREE.ACESFilmicToneMapping;
  renderer.toneMappingExposure = 1.0;

  const scene = new THREE.Scene();
  const stage = createStage(scene);
  stage.setMaxAnisotropy(renderer.capabilities.getMaxAnisotropy());
  const camera = new THREE.PerspectiveCamera(40, 1, 0.05, 200);
  camera.position.set(3, 2, 5);

  const controls = new OrbitControls(camera, canvas);
  controls.enableDamping = true;
  controls.dampingFactor = 0.12;
  controls.maxPolarAngle = Math.PI * 0.495; // stay above the floor
  controls.minDistance = 0.5;
  controls.maxDistance = 40;
  controls.target.set(0, 0.9, 0);
  controls.addEventListener('change', requestRender);
  let userMovedCamera = false; // until then, resizing re-frames the characters
  controls.addEventListener('start', () => { userMovedCamera = true; });

  const figuresGroup = new THREE.Group();
  scene.add(figuresGroup);
  const overlay = createMeshOverlay();
  scene.add(overlay.object);

  let figures = [];
  let frame = 0;
  let raf = 0;
  let disposed = false;

  function requestRender() {
    if (!raf && !disposed) raf = requestAnimationFrame(renderNow);
  }

  function renderNow() {
    raf = 0;
    const moving = controls.update();
    renderer.render(scene, camera);
    onRender?.();
    if (moving) requestRender(); // damping still settling
  }

  function resize() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (!w || !h) return;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    if (!userMovedCamera && figures.length) frameCamera();
    requestRender();
  }
  const resizeObserver = new ResizeObserver(resize);
  resizeObserver.observe(canvas);

  /**
   * Put the camera on a three-quarter view across the line between the first two characters
   * (as they stand in the first frame), far enough that everything the clip ever covers fits.
   */
  function frameCamera() {
    const box = new THREE.Box3();
    for (const f of figures) box.union(f.bounds());
    if (box.isEmpty()) return;

    let side = new THREE.Vector3(1, 0, 0);
    if (figures.length >= 2) {
      const axis = figures[1].centroidAt(0).sub(figures[0].centroidAt(0)).setY(0);
      if (axis.lengthSq() > 1e-4) side = axis.normalize();
    }
    // Horizontal normal to the pair axis (so neither hides the other), turned a little.
    const toCamera = new THREE.Vector3(-side.z, 0, side.x)
      .applyAxisAngle(new THREE.Vector3(0, 1, 0), THREE.MathUtils.degToRad(25));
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
      const x = Math.abs(corner.dot(right)) * margin, y = Math.abs(corner.dot(up)) * margin, z = corner.dot(forward);
      dist = Math.max(dist, x / tanH - z, y / tanV - z);
    }
    camera.position.copy(target).addScaledVector(toCamera, dist);
    controls.target.copy(target);
    camera.near = Math.max(0.01, dist / 100);
    camera.far = dist * 20;
    camera.updateProjectionMatrix();
    scene.fog.near = dist * 1.2;
    scene.fog.far = dist * 4.5;
    controls.update();
    requestRender();
  }

  function setCharacters(characters) {
    for (const f of figures) { figuresGroup.remove(f.object); f.dispose(); }
    figures = (characters ?? []).map(createCapsuleFigure);
    for (const f of figures) { figuresGroup.add(f.object); f.setFrame(frame); }
    userMovedCamera = false;
    resize();
    frameCamera();
  }

  function setFrame(f) {
    frame = f;
    for (const fig of figures) fig.setFrame(f);
    overlay.setFrame(f);
    requestRender();
  }

  resize();
  requestRender();

  return {
    setCharacters,
    setFrame,
    /** Back to the automatic view of the whole clip. */
    frameCamera() { userMovedCamera = false; frameCamera(); },
    /** The vertex track the mesh edges index into: { count, characterOf, positionsAt }. */
    setMeshVertices(vertices, colors = []) { overlay.setVertices(vertices, colors); overlay.setFrame(frame); requestRender(); },
    /** Edges as vertex index pairs (Uint32Array) or null. Returns how many are drawn. */
    setMeshEdges(edges) { const n = overlay.setEdges(edges); overlay.setFrame(frame); requestRender(); return n; },
    setMeshVisible(on) { overlay.setVisible(on); requestRender(); },
    info() {
      return { characters: figures.length, frame, meshEdges: overlay.object.visible ? overlay.edgeCount : 0 };
    },
    dispose() {
      disposed = true;
      if (raf) cancelAnimationFrame(raf);
      resizeObserver.disconnect();
      controls.dispose();
      for (const f of figures) f.dispose();
      overlay.dispose();
      stage.dispose();
      renderer.dispose();
    },
  };
}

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
    requestRender();
  }
  const resizeObserver = new ResizeObserver(resize);
  resizeObserver.observe(canvas);

  /** Put the camera on a three-quarter view across the line between the characters. */
  function frameCamera() {
    const box = new THREE.Box3();
    const centres = figures.map((f) => {
      const b = f.bounds();
      box.union(b);
      return b.getCenter(new THREE.Vector3());
    });
    if (box.isEmpty()) return;
    const centre = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3());
    stage.fitTo(box);

    // Look perpendicular to the pair's axis so neither character hides the other.
    let side = new THREE.Vector3(1, 0, 0);
    if (centres.length >= 2) {
      const axis = centres[1].clone().sub(centres[0]).setY(0);
      if (axis.lengthSq() > 1e-6) side = axis.normalize();
    }
    const view = new THREE.Vector3(-side.z, 0, side.x); // horizontal normal to the pair axis
    view.applyAxisAngle(new THREE.Vector3(0, 1, 0), THREE.MathUtils.degToRad(25)).normalize();

    const target = new THREE.Vector3(centre.x, Math.min(1.0, Math.max(0.6, 0.5 * box.max.y)), centre.z);
    // Fit most of the bounding sphere of everything the clip ever covers (the sphere is loose
    // around a box; the figures rarely fill its corners).
    const radius = Math.max(0.9, 0.38 * size.length());
    const fov = THREE.MathUtils.degToRad(camera.fov);
    const fitH = radius / Math.sin(fov / 2);
    const fitW = radius / Math.sin(Math.atan(Math.tan(fov / 2) * camera.aspect));
    const dist = 1.05 * Math.max(fitH, fitW);
    const elevation = THREE.MathUtils.degToRad(16);
    camera.position.copy(target)
      .addScaledVector(view, dist * Math.cos(elevation))
      .add(new THREE.Vector3(0, dist * Math.sin(elevation), 0));
    controls.target.copy(target);
    scene.fog.near = dist * 1.2;
    scene.fog.far = dist * 4.5;
    camera.near = Math.max(0.01, dist / 100);
    camera.far = dist * 20;
    camera.updateProjectionMatrix();
    controls.update();
    requestRender();
  }

  function setCharacters(characters) {
    for (const f of figures) { figuresGroup.remove(f.object); f.dispose(); }
    figures = (characters ?? []).map(createCapsuleFigure);
    for (const f of figures) { figuresGroup.add(f.object); f.setFrame(frame); }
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
    frameCamera,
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

// The three.js viewer: a canvas, a stage, one capsule figure per character (plus an optional
// translucent ghost of the original motion), overlays (interaction mesh, collision capsules,
// planted feet, centre of gravity and support polygon), joint picking with a 3D gizmo and an
// orbit camera that can follow the pair. It knows nothing about React or the scene model;
// callers hand it plain arrays and push state one way:
//   const viewer = createViewer(canvas);
//   viewer.setCharacters([{ name, color, jointNames, parents, frames, frameCount }]);
//   viewer.setCharacterFrames([frames | { frames, vertexOf, stride }, ...]);  // new motion (capsule-figure.js)
//   viewer.setGhost([...] | null); viewer.setFrame(f);
//   viewer.setTrack({ count, characterOf, positionsAt }, colors, floorY)  // overlays' vertices
//   viewer.setMeshEdges(edges); viewer.setBones(bones); viewer.setPlants(plants); viewer.setBodies(bodies)
//   viewer.setLayers({ mesh, ghost, capsules, plants, balance }); viewer.setFollow(on)
//   viewer.setJointEditing({ selection, onSelect, onDragEnd, onHover })
//     while a joint is dragged its figure shows the IK preview (drag-preview.js) until the next
//     solve's frames arrive (setCharacterFrames) or the playhead moves
//   viewer.setTargets([...]); viewer.setTargetMotions([...]); viewer.setTargetGhosts([...])
//   viewer.setSourceColors([colors | null, ...])   (target-layer.js: the user's own characters)
//   viewer.setLayers({ targets, restGhost })      targets: draw a character as its target
//   viewer.setProps([{ name, box, poses, kind }])   the scene's props (prop-meshes.js)
// It renders on demand (after a change or while the camera is moving), not in a busy loop.
import * as THREE from 'three';
import { createStage } from './stage.js';
import { createCapsuleFigure } from './capsule-figure.js';
import { createMeshOverlay } from './mesh-overlay.js';
import { createCollisionCapsules } from './collision-capsules.js';
import { createPlantsOverlay } from './plants-overlay.js';
import { createBalanceOverlay } from './balance-overlay.js';
import { createJointEditor } from './joint-editor.js';
import { figuresCentre, frameCameraOn, frameSphereOn, selectionSphere } from './camera-framing.js';
import { createTargetLayer } from './target-layer.js';
import { createPropMeshes } from './prop-meshes.js';
import { createDragPreview } from './drag-preview.js';
import { createRenderer } from './renderer.js';
import { createProgramWarmup } from './program-warmup.js';
import { createOrbitControls } from './orbit-controls.js';

const GHOST_COLOR = '#d9dee8';
const BUFFER_SLACK = 0.2; // of the canvas's width or height: how far its drawing buffer may be off
const bufferSize = new THREE.Vector2();

export function createViewer(canvas, { onRender } = {}) {
  const renderer = createRenderer(canvas);

  const scene = new THREE.Scene();
  const stage = createStage(scene);
  stage.setMaxAnisotropy(renderer.capabilities.getMaxAnisotropy());
  const camera = new THREE.PerspectiveCamera(40, 1, 0.05, 200);
  camera.position.set(3, 2, 5);
  const warmup = createProgramWarmup({ renderer, scene, camera, onReady: requestRender });

  // The gizmo listens first, so a drag on it never turns the camera.
  const joints = createJointEditor({ camera, canvas, scene, onChange: requestRender });
  let userMovedCamera = false; // until then, resizing re-frames the characters
  const controls = createOrbitControls(camera, canvas, {
    onChange: requestRender,
    onStart: () => (userMovedCamera = true),
  });
  joints.gizmo.addEventListener('dragging-changed', (e) => {
    controls.enabled = !e.value;
  });
  const preview = createDragPreview(() => figures, requestRender);

  const figuresGroup = new THREE.Group();
  const ghostGroup = new THREE.Group();
  scene.add(figuresGroup, ghostGroup);
  const mesh = createMeshOverlay();
  const capsules = createCollisionCapsules();
  const plants = createPlantsOverlay();
  const balance = createBalanceOverlay();
  const targets = createTargetLayer();
  scene.add(mesh.object, capsules.object, plants.object, balance.object, targets.object);

  let figures = [];
  let ghosts = [];
  let layers = {
    mesh: false,
    ghost: false,
    capsules: false,
    plants: false,
    balance: false,
    targets: true,
    restGhost: true,
  };
  let follow = false;
  let followAnchor = null;
  let frame = 0;
  let raf = 0;
  let disposed = false;

  function requestRender() {
    if (!raf && !disposed) raf = requestAnimationFrame(renderNow);
  }
  // new content: what is hidden gets its programs linked at idle, before a layer shows it; a new
  // object drawn at once (root) waits off screen while a program it needs is linked
  function changed(root = null) {
    warmup.hold(root);
    warmup.prepare();
    requestRender();
  }

  function renderNow() {
    raf = 0;
    const moving = controls.update();
    renderer.render(scene, camera);
    onRender?.();
    if (moving) requestRender(); // damping still settling
  }

  function resize() {
    const w = canvas.clientWidth,
      h = canvas.clientHeight;
    if (!w || !h) return;
    // a new drawing buffer waits until the GPU process has drawn every frame queued (seconds with
    // software GL on a busy machine): the buffer is stretched over small changes of the layout (the
    // progress bar, a message, the break rows) and follows the canvas only past BUFFER_SLACK
    const had = renderer.getSize(bufferSize);
    if (Math.abs(had.x - w) > BUFFER_SLACK * w || Math.abs(had.y - h) > BUFFER_SLACK * h) renderer.setSize(w, h, false);
    camera.aspect = w / h; // the camera's aspect is the box's: the stretched picture keeps its proportions
    camera.updateProjectionMatrix();
    if (!userMovedCamera && figures.length) frameCamera();
    requestRender();
  }
  const resizeObserver = new ResizeObserver(resize);
  resizeObserver.observe(canvas);

  function frameCamera() {
    const box = new THREE.Box3();
    for (const f of figures) box.union(f.bounds());
    if (box.isEmpty()) return;
    frameCameraOn({ box, figures, camera, controls, stage, fog: scene.fog });
    followAnchor = pairCentre();
    requestRender();
  }

  function frameSelection() {
    const sphere = selectionSphere(figures, joints.selection);
    if (!sphere) return;
    frameSphereOn({ ...sphere, camera, controls });
    userMovedCamera = true; // a resize keeps this view
    followAnchor = pairCentre();
    requestRender();
  }

  const pairCentre = () => figuresCentre(figures, frame);

  function applyFollow() {
    if (!follow || !figures.length) return;
    const now = pairCentre();
    if (followAnchor) {
      const d = now.clone().sub(followAnchor);
      camera.position.add(d);
      controls.target.add(d);
    }
    followAnchor = now;
  }

  // a character drawn as its target hides its capsules
  function showFigures() {
    figures.forEach((f, i) => f.setVisible(!targets.replaces(i)));
  }

  function setCharacters(characters) {
    for (const f of figures) {
      figuresGroup.remove(f.object);
      f.dispose();
    }
    preview.forget();
    figures = (characters ?? []).map((c) => createCapsuleFigure(c));
    for (const f of figures) {
      figuresGroup.add(f.object);
      f.setFrame(frame);
    }
    changed(figuresGroup);
    joints.setFigures(figures);
    userMovedCamera = false;
    resize();
    frameCamera();
  }

  const propMeshes = createPropMeshes();
  scene.add(propMeshes.object);

  function setFrame(f) {
    if (f !== frame && !joints.dragging) preview.clear(); // the preview is of the edited frame
    frame = f;
    propMeshes.setFrame(f);
    for (const fig of figures) fig.setFrame(f);
    for (const g of ghosts) g.setFrame(f);
    targets.setFrame(f);
    mesh.setFrame(f);
    capsules.setFrame(f);
    plants.setFrame(f);
    balance.setFrame(f);
    applyFollow();
    joints.update();
    requestRender();
  }

  resize();
  requestRender();

  return {
    setCharacters,
    /** The props: [{ name, kind, box, poses (12 per solver frame) }]. */
    setProps(list) {
      propMeshes.setProps(list);
      propMeshes.setFrame(frame);
      changed(propMeshes.object);
    },
    setFrame,
    /** New motion, same skeletons: per character joint frames or { frames, vertexOf, stride }. */
    setCharacterFrames(list) {
      if (!joints.dragging) preview.clear(); // the solve landed: it replaces the preview
      figures.forEach((f, i) => {
        const e = list?.[i];
        if (ArrayBuffer.isView(e)) f.setFrames(e);
        else if (e) f.setFrames(e.frames, undefined, e);
      });
      if (joints.dragging) preview.rebase();
      joints.update();
      requestRender();
    },
    /** The original motion as translucent figures ([{ parents, jointNames, frames, frameCount }] or null). */
    setGhost(characters) {
      for (const g of ghosts) {
        ghostGroup.remove(g.object);
        g.dispose();
      }
      ghosts = (characters ?? []).map((c) =>
        createCapsuleFigure({ ...c, color: GHOST_COLOR }, { opacity: 0.3, castShadow: false, radiusScale: 1.02 }),
      );
      for (const g of ghosts) {
        ghostGroup.add(g.object);
        g.setFrame(frame);
      }
      ghostGroup.visible = layers.ghost;
      changed(ghostGroup);
    },
    /** F: the camera on the selected joint, else on both characters, at the distance that fits. */
    frameSelection,
    /** The orbit camera now: { target, position } (world metres), for tests. */
    cameraState() {
      return { target: controls.target.toArray(), position: camera.position.toArray() };
    },
    /** Back to the automatic view of the whole clip. */
    frameCamera() {
      userMovedCamera = false;
      frameCamera();
    },
    setFollow(on) {
      follow = !!on;
      followAnchor = pairCentre();
      requestRender();
    },
    /** The vertex track the overlays draw from: { count, characterOf, positionsAt }. */
    setTrack(track, colors = [], floorY = 0) {
      mesh.setVertices(track, colors);
      mesh.setFrame(frame);
      capsules.setTrack(track);
      plants.setTrack(track, floorY);
      balance.setTrack(track, floorY);
      changed();
    },
    /** Edges as vertex index pairs (Uint32Array) or null. Returns how many are drawn. */
    setMeshEdges(edges) {
      const n = mesh.setEdges(edges);
      mesh.setFrame(frame);
      requestRender(); // the playhead's edges, every frame while shown: new data, never a new program
      return n;
    },
    setMeshVisible(on) {
      layers = { ...layers, mesh: !!on };
      mesh.setVisible(on);
      requestRender();
    },
    setBones(bones) {
      capsules.setBones(bones);
      capsules.setFrame(frame);
      changed();
    },
    setPlants(list) {
      plants.setPlants(list);
      balance.setPlants(list);
      changed();
    },
    setBodies(bodies) {
      balance.setBodies(bodies);
      balance.setFrame(frame);
      changed();
    },
    /** The performers' target characters: [{ name, color, joints, mesh } | null] per character. */
    setTargets(list) {
      targets.setTargets(list);
      showFigures();
      changed(targets.object);
    },
    /** Their motion: [{ frames, quaternions, hipsLocal, world, hips } | null] per character. */
    setTargetMotions(list) {
      targets.setMotions(list);
      targets.setFrame(frame);
      showFigures();
      requestRender();
    },
    /** Their rest poses over the capture: [{ jointNames, parents, positions, colors } | null]. */
    setTargetGhosts(list) {
      targets.setGhosts(list);
      changed(targets.object);
    },
    /** Colours per joint of the capture figures (the mapped chains), or null per character. */
    setSourceColors(list) {
      figures.forEach((f, i) => f.setJointColors(list?.[i] ?? null));
      requestRender();
    },
    /** The screen rectangle (CSS pixels) of character i's target as drawn now, or null. */
    targetScreenBox(i) {
      return targets.screenBox(i, camera, canvas);
    },
    setLayers(next) {
      layers = { ...layers, ...next };
      targets.setLayers(layers);
      showFigures();
      mesh.setVisible(layers.mesh);
      ghostGroup.visible = !!layers.ghost;
      capsules.setVisible(layers.capsules);
      capsules.setFrame(frame);
      plants.setVisible(layers.plants);
      plants.setFrame(frame);
      balance.setVisible(layers.balance);
      balance.setFrame(frame);
      requestRender();
    },
    /** Joint picking and the gizmo: { enabled, selection, onSelect, onDragEnd }. */
    setJointEditing({ enabled = true, selection = null, onSelect, onDragEnd, onHover } = {}) {
      joints.setCallbacks({
        onSelect,
        onHover,
        onDragMove: preview.show,
        onDragEnd: (e) => {
          preview.show(e);
          onDragEnd?.(e);
        },
      });
      joints.setEnabled(enabled);
      joints.setSelection(enabled ? selection : null);
      requestRender();
    },
    /** The props as drawn at the current frame (prop-meshes.js drawn()). */
    drawnProps() {
      return propMeshes.drawn();
    },
    projectJoint(character, joint) {
      return joints.projectJoint(character, joint);
    },
    /** World position of a joint as drawn now (the drag's preview, if any) and in the motion. */
    jointPosition(character, joint) {
      const fig = figures[character];
      if (!fig || joint >= fig.jointCount) return null;
      return { shown: fig.jointAt(joint).toArray(), motion: fig.motionJointAt(joint).toArray() };
    },
    /** Shader programs (program-warmup.js info()), for tests. */
    shaders: () => warmup.info(),
    info() {
      return {
        characters: figures.length,
        frame,
        meshEdges: mesh.object.visible ? mesh.edgeCount : 0,
        ghosts: ghostGroup.visible ? ghosts.length : 0,
        capsules: capsules.count,
        plants: plants.count,
        balance: balance.count,
        props: propMeshes.count,
        selection: joints.selection,
        dragging: joints.dragging,
        dragAxis: joints.dragAxis,
        preview: figures.some((f) => f.posed),
        ...targets.info(),
      };
    },
    dispose() {
      disposed = true;
      warmup.dispose();
      if (raf) cancelAnimationFrame(raf);
      resizeObserver.disconnect();
      joints.dispose();
      controls.dispose();
      for (const f of figures) f.dispose();
      for (const g of ghosts) g.dispose();
      targets.dispose();
      mesh.dispose();
      capsules.dispose();
      plants.dispose();
      balance.dispose();
      stage.dispose();
      renderer.dispose();
    },
  };
}

// Posture editing in the view: a joint under the pointer is highlighted (and the cursor says it
// can be picked), a click near a joint selects it (screen-space pick), a TransformControls gizmo
// on the selected joint drags it in 3D. Reports through callbacks only:
//   onHover({ character, joint, name, x, y } | null)   x, y: the joint on the canvas (CSS px)
//   onSelect({ character, joint } | null)
//   onDragMove({ character, joint, position: [x,y,z] })  every pointer move of a drag
//   onDragEnd({ character, joint, position: [x,y,z] })
// Plain data in: figures with jointAt(j), jointName(j) and jointCount; knows nothing about
// edits or React.
import * as THREE from 'three';
import { TransformControls } from 'three/examples/jsm/controls/TransformControls.js';

const PICK_PX = 16;
const CLICK_PX = 5;

export function createJointEditor({ camera, canvas, scene, onChange }) {
  const proxy = new THREE.Object3D();
  proxy.name = 'joint-proxy';
  scene.add(proxy);
  const gizmo = new TransformControls(camera, canvas);
  gizmo.setMode('translate');
  gizmo.setSize(0.8);
  const helper = gizmo.getHelper();
  scene.add(helper);
  gizmo.addEventListener('change', () => onChange?.());

  const marker = new THREE.Mesh(
    new THREE.SphereGeometry(1, 16, 12),
    new THREE.MeshBasicMaterial({ color: 0xffffff, transparent: true, opacity: 0.85, depthTest: false }),
  );
  marker.renderOrder = 20;
  marker.visible = false;
  scene.add(marker);
  const hoverMarker = new THREE.Mesh(
    new THREE.SphereGeometry(1, 16, 12),
    new THREE.MeshBasicMaterial({ color: 0xffd166, transparent: true, opacity: 0.9, depthTest: false }),
  );
  hoverMarker.name = 'joint-hover';
  hoverMarker.renderOrder = 21;
  hoverMarker.visible = false;
  scene.add(hoverMarker);

  let figures = [];
  let selected = null; // { character, joint }
  let hovered = null; // { character, joint }
  let enabled = true;
  let down = null;
  let callbacks = {};
  const v = new THREE.Vector3();

  function screenOf(world) {
    v.copy(world).project(camera);
    const r = canvas.getBoundingClientRect();
    return { x: (v.x * 0.5 + 0.5) * r.width, y: (-v.y * 0.5 + 0.5) * r.height, inFront: v.z < 1 };
  }

  function pick(clientX, clientY) {
    const r = canvas.getBoundingClientRect();
    const x = clientX - r.left,
      y = clientY - r.top;
    let best = null,
      bestD = PICK_PX;
    const w = new THREE.Vector3();
    figures.forEach((fig, c) => {
      for (let j = 0; j < fig.jointCount; j++) {
        const s = screenOf(fig.jointAt(j, w));
        if (!s.inFront) continue;
        const d = Math.hypot(s.x - x, s.y - y);
        if (d < bestD) {
          bestD = d;
          best = { character: c, joint: j };
        }
      }
    });
    return best;
  }

  function place() {
    const fig = selected && figures[selected.character];
    if (!fig || selected.joint >= fig.jointCount) {
      gizmo.detach();
      marker.visible = false;
      return;
    }
    if (!gizmo.dragging) fig.jointAt(selected.joint, proxy.position);
    marker.position.copy(proxy.position);
    marker.scale.setScalar(markerScale(proxy.position));
    marker.visible = true;
    if (gizmo.object !== proxy) gizmo.attach(proxy);
  }

  gizmo.addEventListener('mouseUp', () => {
    if (!selected) return;
    const p = proxy.position;
    callbacks.onDragEnd?.({ ...selected, position: [p.x, p.y, p.z] });
  });
  gizmo.addEventListener('objectChange', () => {
    marker.position.copy(proxy.position);
    if (!selected || !gizmo.dragging) return;
    const p = proxy.position;
    callbacks.onDragMove?.({ ...selected, position: [p.x, p.y, p.z] });
  });
  gizmo.addEventListener('dragging-changed', (e) => {
    canvas.style.cursor = e.value ? 'grabbing' : '';
    if (e.value) setHover(null);
  });

  const markerScale = (at) => 0.025 * Math.max(1, camera.position.distanceTo(at) / 4);
  function setHover(hit) {
    const same = hit && hovered && hit.character === hovered.character && hit.joint === hovered.joint;
    if (same || (!hit && !hovered)) return;
    hovered = hit;
    const fig = hit && figures[hit.character];
    hoverMarker.visible = !!fig;
    if (fig) {
      fig.jointAt(hit.joint, hoverMarker.position);
      hoverMarker.scale.setScalar(markerScale(hoverMarker.position) * 1.35);
    }
    onChange?.();
    if (!fig) return callbacks.onHover?.(null);
    const s = screenOf(hoverMarker.position);
    callbacks.onHover?.({ ...hit, name: fig.jointName(hit.joint), x: s.x, y: s.y });
  }
  // the gizmo's own pointermove listener ran first (it was made first): its axis is current
  const onMove = (e) => {
    if (!enabled || gizmo.dragging || e.buttons) return;
    const hit = gizmo.axis !== null ? null : pick(e.clientX, e.clientY);
    setHover(hit);
    canvas.style.cursor = gizmo.axis !== null ? 'grab' : hit ? 'pointer' : '';
  };
  const onLeave = () => {
    setHover(null);
    if (!gizmo.dragging) canvas.style.cursor = '';
  };

  const onDown = (e) => {
    setHover(null); // the view may turn under the pointer now
    if (e.button === 0) down = { x: e.clientX, y: e.clientY, onGizmo: gizmo.axis !== null };
  };
  const onUp = (e) => {
    if (!down || e.button !== 0) return;
    const moved = Math.hypot(e.clientX - down.x, e.clientY - down.y);
    const wasGizmo = down.onGizmo;
    down = null;
    if (!enabled || wasGizmo || moved > CLICK_PX) return;
    const hit = pick(e.clientX, e.clientY);
    callbacks.onSelect?.(hit);
  };
  canvas.addEventListener('pointerdown', onDown, true);
  canvas.addEventListener('pointerup', onUp);
  canvas.addEventListener('pointermove', onMove);
  canvas.addEventListener('pointerleave', onLeave);

  return {
    gizmo,
    setCallbacks(cb) {
      callbacks = cb ?? {};
    },
    setFigures(list) {
      setHover(null);
      figures = list;
      place();
    },
    setSelection(sel) {
      selected = sel && Number.isInteger(sel.character) ? { character: sel.character, joint: sel.joint } : null;
      if (!selected) {
        gizmo.detach();
        marker.visible = false;
        return;
      }
      place();
    },
    get selection() {
      return selected;
    },
    get dragging() {
      return gizmo.dragging;
    },
    /** The gizmo handle being dragged ('XYZ' is the free move in the view plane), else null. */
    get dragAxis() {
      return gizmo.dragging ? gizmo.axis : null;
    },
    setEnabled(on) {
      enabled = !!on;
      gizmo.enabled = enabled;
      if (!enabled) setHover(null);
      if (!enabled) {
        gizmo.detach();
        marker.visible = false;
      } else place();
    },
    /** Follow the joint after a frame change or a new solve (not while dragging); drop the hover. */
    update() {
      if (selected) place();
      setHover(null); // the joint has moved from under the pointer (and its label with it)
    },
    get hover() {
      return hovered;
    },
    /** Screen position (CSS pixels in the canvas) of a joint, for tools and tests. */
    projectJoint(character, joint) {
      const fig = figures[character];
      if (!fig) return null;
      const s = screenOf(fig.jointAt(joint, new THREE.Vector3()));
      return { x: s.x, y: s.y };
    },
    dispose() {
      canvas.removeEventListener('pointerdown', onDown, true);
      canvas.removeEventListener('pointerup', onUp);
      canvas.removeEventListener('pointermove', onMove);
      canvas.removeEventListener('pointerleave', onLeave);
      gizmo.detach();
      gizmo.dispose();
      scene.remove(helper, proxy, marker, hoverMarker);
      for (const m of [marker, hoverMarker]) {
        m.geometry.dispose();
        m.material.dispose();
      }
    },
  };
}

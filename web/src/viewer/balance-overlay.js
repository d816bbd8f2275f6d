// Centre of gravity and support polygon per character: a sphere at the mass-weighted centre of
// the bones, a drop line to the floor, and the convex hull of the feet on the floor (the
// planted ones when plants are known, else those near the floor). Plain data in:
// bodies [{ color, bones: [{ a, b, mass }], feet: [vertex, ...] }], a vertex track, floor height.
import * as THREE from 'three';
import { sharedMaterial } from './shared-materials.js';
import { trackOverlay } from './track-overlay.js';

const NEAR_FLOOR = 0.06; // metres: a foot vertex this close to the floor supports

function hull(points) {
  const p = points.slice().sort((u, w) => u[0] - w[0] || u[1] - w[1]);
  if (p.length < 3) return p;
  const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  const lower = [],
    upper = [];
  for (const q of p) {
    while (lower.length >= 2 && cross(lower[lower.length - 2], lower[lower.length - 1], q) <= 0) lower.pop();
    lower.push(q);
  }
  for (let i = p.length - 1; i >= 0; i--) {
    const q = p[i];
    while (upper.length >= 2 && cross(upper[upper.length - 2], upper[upper.length - 1], q) <= 0) upper.pop();
    upper.push(q);
  }
  return lower.slice(0, -1).concat(upper.slice(0, -1));
}

export function createBalanceOverlay() {
  const group = new THREE.Group();
  group.name = 'balance';
  group.visible = false;
  let parts = [];
  let bodies = [],
    plants = [];
  const { at, update, handle } = trackOverlay(group, (p) => draw(p));

  function rebuild() {
    for (const p of parts) {
      group.remove(p.sphere, p.drop, p.poly);
      p.sphere.geometry.dispose();
      p.drop.geometry.dispose();
      p.poly.geometry.dispose();
    }
    parts = bodies.map((b) => {
      const color = new THREE.Color(b.color).lerp(new THREE.Color(0xffffff), 0.35);
      const hex = color.getHexString();
      const fill = sharedMaterial(
        `balance fill ${hex}`,
        () => new THREE.MeshBasicMaterial({ color, depthTest: false }),
      );
      const line = sharedMaterial(
        `balance line ${hex}`,
        () => new THREE.LineBasicMaterial({ color, depthTest: false }),
      );
      const sphere = new THREE.Mesh(new THREE.SphereGeometry(0.045, 16, 12), fill);
      sphere.renderOrder = 12;
      const drop = new THREE.Line(
        new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]),
        line,
      );
      drop.renderOrder = 12;
      const poly = new THREE.LineLoop(new THREE.BufferGeometry(), line);
      poly.renderOrder = 12;
      poly.geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * 32), 3));
      for (const o of [sphere, drop, poly]) {
        o.frustumCulled = false;
        group.add(o);
      }
      return { sphere, drop, poly };
    });
    update();
  }

  function draw(p) {
    if (!p) return;
    const { frame, floorY } = at;
    bodies.forEach((body, i) => {
      const part = parts[i];
      let m = 0,
        x = 0,
        y = 0,
        z = 0;
      for (const bone of body.bones) {
        const w = bone.mass;
        m += w;
        x += w * 0.5 * (p[3 * bone.a] + p[3 * bone.b]);
        y += w * 0.5 * (p[3 * bone.a + 1] + p[3 * bone.b + 1]);
        z += w * 0.5 * (p[3 * bone.a + 2] + p[3 * bone.b + 2]);
      }
      if (m > 0) {
        x /= m;
        y /= m;
        z /= m;
      }
      part.sphere.position.set(x, y, z);
      const d = part.drop.geometry.getAttribute('position');
      d.setXYZ(0, x, y, z);
      d.setXYZ(1, x, floorY + 0.005, z);
      d.needsUpdate = true;
      const planted = plants.length
        ? body.feet.filter((v) => plants.some(([pv, a, b]) => pv === v && frame >= a && frame <= b))
        : body.feet.filter((v) => p[3 * v + 1] - floorY < NEAR_FLOOR);
      const pts = hull(planted.map((v) => [p[3 * v], p[3 * v + 2]])).slice(0, 32);
      const attr = part.poly.geometry.getAttribute('position');
      pts.forEach(([px, pz], k) => attr.setXYZ(k, px, floorY + 0.006, pz));
      attr.needsUpdate = true;
      part.poly.geometry.setDrawRange(0, pts.length);
      part.poly.visible = pts.length >= 2;
    });
  }

  return handle({
    count: () => bodies.length,
    setBodies(list) {
      bodies = list ?? [];
      rebuild();
    },
    setPlants(list) {
      plants = list ?? [];
      update();
    },
    dispose() {
      bodies = [];
      rebuild();
    },
  });
}

// The interaction mesh drawn as thin lines over the figures, plus a dot per vertex.
// Edges between the two characters (the ones that carry the interaction) are bright; edges
// inside one character take a light tint of that character's colour.
// Plain data in: vertices { count, characterOf: Int32Array, positionsAt(frame, out) }, edges
// Uint32Array of vertex index pairs, character colours.
import * as THREE from 'three';

const CROSS_COLOR = new THREE.Color(0xffd34d);

/** Drops pairs that point outside the vertex track (a stale answer for another scene). */
function validEdges(e, count) {
  let ok = true;
  for (let k = 0; k < e.length && ok; k++) ok = e[k] < count;
  if (ok) return e.length & 1 ? e.subarray(0, e.length - 1) : e;
  const kept = [];
  for (let k = 0; k + 1 < e.length; k += 2) if (e[k] < count && e[k + 1] < count) kept.push(e[k], e[k + 1]);
  return kept.length ? Uint32Array.from(kept) : null;
}

export function createMeshOverlay() {
  const group = new THREE.Group();
  group.name = 'interaction-mesh';
  group.renderOrder = 10;
  group.visible = false;

  const lineGeometry = new THREE.BufferGeometry();
  const lines = new THREE.LineSegments(
    lineGeometry,
    new THREE.LineBasicMaterial({
      vertexColors: true,
      transparent: true,
      opacity: 0.75,
      depthTest: false,
      depthWrite: false,
    }),
  );
  lines.frustumCulled = false;
  lines.renderOrder = 10;

  const pointGeometry = new THREE.BufferGeometry();
  const points = new THREE.Points(
    pointGeometry,
    new THREE.PointsMaterial({
      color: 0xffffff,
      size: 4,
      sizeAttenuation: false,
      transparent: true,
      opacity: 0.9,
      depthTest: false,
      depthWrite: false,
    }),
  );
  points.frustumCulled = false;
  points.renderOrder = 11;
  group.add(lines, points);

  let vertices = null;
  let colors = [];
  let edges = null;
  let frame = 0;
  let scratch = new Float64Array(0);

  function rebuild() {
    const E = edges && vertices ? edges.length >> 1 : 0;
    const pos = new Float32Array(Math.max(1, E) * 6);
    const col = new Float32Array(Math.max(1, E) * 6);
    const tint = colors.map((c) => new THREE.Color(c).lerp(new THREE.Color(0xffffff), 0.45));
    for (let e = 0; e < E; e++) {
      const i = edges[2 * e],
        k = edges[2 * e + 1];
      const ci = vertices.characterOf[i],
        ck = vertices.characterOf[k];
      const c = ci !== ck ? CROSS_COLOR : (tint[ci] ?? CROSS_COLOR);
      c.toArray(col, 6 * e);
      c.toArray(col, 6 * e + 3);
    }
    lineGeometry.setAttribute('position', new THREE.BufferAttribute(pos, 3).setUsage(THREE.DynamicDrawUsage));
    lineGeometry.setAttribute('color', new THREE.BufferAttribute(col, 3));
    lineGeometry.setDrawRange(0, 2 * E);
    const V = vertices ? vertices.count : 0;
    pointGeometry.setAttribute(
      'position',
      new THREE.BufferAttribute(new Float32Array(Math.max(1, V) * 3), 3).setUsage(THREE.DynamicDrawUsage),
    );
    pointGeometry.setDrawRange(0, V);
    update();
  }

  function update() {
    if (!vertices) return;
    const V = vertices.count;
    if (scratch.length !== 3 * V) scratch = new Float64Array(3 * V);
    const p = vertices.positionsAt(frame, scratch);
    const pts = pointGeometry.getAttribute('position');
    for (let k = 0; k < 3 * V; k++) pts.array[k] = p[k];
    pts.needsUpdate = true;
    const E = edges ? edges.length >> 1 : 0;
    const pos = lineGeometry.getAttribute('position');
    if (!pos) return;
    for (let e = 0; e < E; e++) {
      const i = 3 * edges[2 * e],
        k = 3 * edges[2 * e + 1],
        o = 6 * e;
      pos.array[o] = p[i];
      pos.array[o + 1] = p[i + 1];
      pos.array[o + 2] = p[i + 2];
      pos.array[o + 3] = p[k];
      pos.array[o + 4] = p[k + 1];
      pos.array[o + 5] = p[k + 2];
    }
    pos.needsUpdate = true;
  }

  return {
    object: group,
    /** The vertex track the edges index into, and one colour per character. */
    setVertices(v, characterColors = []) {
      vertices = v;
      colors = characterColors;
      edges = null;
      rebuild();
    },
    /** Edges (vertex index pairs) to draw, or null for none. Returns the number drawn. */
    setEdges(e) {
      edges = e && e.length >= 2 && vertices ? validEdges(e, vertices.count) : null;
      rebuild();
      return edges ? edges.length >> 1 : 0;
    },
    setFrame(f) {
      frame = f;
      update();
    },
    setVisible(on) {
      group.visible = !!on;
    },
    get edgeCount() {
      return edges && vertices ? edges.length >> 1 : 0;
    },
    dispose() {
      lineGeometry.dispose();
      lines.material.dispose();
      pointGeometry.dispose();
      points.material.dispose();
    },
  };
}

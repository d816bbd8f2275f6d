// Props (issue 18): the readers (GLB node, BVH root) and the writer agree, the sample points are
// the box's lattice with its corners first, the fitted pose recovers a rigid motion, and the solver
// input puts the props' points after the bodies' with their section in the scene buffer.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readPropFile } from '../formats/prop-file.js';
import { writePropGLB } from '../formats/prop-gltf-write.js';
import { writeBVH } from '../formats/bvh.js';
import { PROP_POINTS, fitPropPose, propLocalPoints, transformPoints } from '../scene/prop.js';
import { propCharacter } from '../solver/export-props.js';
import { makePropScene } from '../demo/prop-scenes.js';
import { makeScene } from '../scene/scene.js';
import { buildSolverInput, encodeSolverInput } from '../solver/solver-input.js';

function turningProp(frames = 5) {
  const pose = new Float64Array(frames * 12);
  for (let f = 0; f < frames; f++) {
    const a = 0.4 * f,
      c = Math.cos(a),
      s = Math.sin(a);
    pose.set([c, 0, s, 0, 1, 0, -s, 0, c, 0.1 * f, 1 + 0.02 * f, -0.3], f * 12);
  }
  return {
    name: 'crate',
    kind: 'moving',
    scaleWith: null,
    box: { min: [-0.2, -0.1, -0.3], max: [0.25, 0.15, 0.3] },
    frameTime: 1 / 30,
    frameCount: frames,
    pose,
  };
}

const close = (a, b, eps, what) =>
  a.forEach((x, i) => assert.ok(Math.abs(x - b[i]) < eps, `${what}[${i}]: ${x} vs ${b[i]}`));

test('sample points: 26 lattice points, the 8 corners first in bit order', () => {
  const box = { min: [-1, -2, -3], max: [1, 2, 3] };
  const p = propLocalPoints(box);
  assert.equal(p.length, PROP_POINTS * 3);
  for (let c = 0; c < 8; c++)
    close(
      Array.from(p.subarray(3 * c, 3 * c + 3)),
      [c & 1 ? 1 : -1, c & 2 ? 2 : -2, c & 4 ? 3 : -3],
      1e-12,
      `corner ${c}`,
    );
  const keys = new Set();
  for (let i = 0; i < PROP_POINTS; i++) keys.add(Array.from(p.subarray(3 * i, 3 * i + 3)).join());
  assert.equal(keys.size, PROP_POINTS, 'no point twice');
  assert.ok(!keys.has('0,0,0'), 'the centre is not on the surface');
});

test('a GLB written from a prop reads back with its box and its motion', () => {
  const prop = turningProp();
  const back = readPropFile(writePropGLB(prop), 'crate.glb', { fps: 30 });
  assert.equal(back.kind, 'moving');
  assert.equal(back.frameCount, prop.frameCount);
  close(back.box.min, prop.box.min, 1e-6, 'min');
  close(back.box.max, prop.box.max, 1e-6, 'max');
  close(Array.from(back.pose), Array.from(prop.pose), 1e-5, 'pose');
  const still = readPropFile(writePropGLB({ ...prop, frameCount: 1, pose: prop.pose.slice(0, 12) }), 'crate.glb');
  assert.equal(still.kind, 'fixed');
  assert.equal(still.frameCount, 1);
});

test('a one-root BVH prop (the export) reads back as the same motion', () => {
  const prop = turningProp();
  const text = writeBVH(propCharacter(prop, prop.pose, prop.frameTime), { includeRestFrame: false });
  const back = readPropFile(new TextEncoder().encode(text), 'crate.bvh');
  assert.equal(back.frameCount, prop.frameCount);
  const local = propLocalPoints(prop.box),
    localBack = propLocalPoints(back.box);
  for (let f = 0; f < prop.frameCount; f++) {
    const a = transformPoints(prop.pose.subarray(f * 12, f * 12 + 12), local);
    const b = transformPoints(back.pose.subarray(f * 12, f * 12 + 12), localBack);
    close(Array.from(b), Array.from(a), 1e-4, `frame ${f} points`);
  }
});

test('a BVH with a skeleton is not a prop', () => {
  const { characters } = makePropScene('wall');
  const text = writeBVH(characters[0], { includeRestFrame: false });
  assert.throws(() => readPropFile(new TextEncoder().encode(text), 'leaner.bvh'), /single root joint/);
  assert.throws(() => readPropFile(new Uint8Array([1, 2, 3]), 'x.obj'), /unsupported prop file type/);
  assert.throws(() => readPropFile(new Uint8Array([0x67, 0x6c, 0x54, 0x46, 2, 0, 0, 0]), 'x.glb'), /damaged|cut off/);
});

test('fitPropPose recovers the pose from the moved points', () => {
  const prop = turningProp();
  const local = propLocalPoints(prop.box);
  for (let f = 0; f < prop.frameCount; f++) {
    const pose = prop.pose.subarray(f * 12, f * 12 + 12);
    close(Array.from(fitPropPose(prop, transformPoints(pose, local))), Array.from(pose), 1e-9, `frame ${f}`);
  }
});

test('the solver input: prop points after the bodies, one character each, the props section encoded', () => {
  const { characters, props } = makePropScene('carry');
  const scene = makeScene(characters);
  const plain = buildSolverInput(scene, { fps: 30 });
  scene.props = props;
  const input = buildSolverInput(scene, { fps: 30 });
  assert.equal(input.vertices, plain.vertices + PROP_POINTS);
  assert.equal(input.characters.length, 3);
  assert.equal(input.props[0].character, 2);
  assert.equal(input.props[0].points[0], plain.vertices);
  assert.ok(input.vertexCharacter.slice(plain.vertices).every((c) => c === 2));
  // the bodies' positions are unchanged by the prop
  for (let i = 0; i < input.frames; i += 17) {
    close(
      Array.from(input.positions.subarray(i * input.vertices * 3, (i * input.vertices + plain.vertices) * 3)),
      Array.from(plain.positions.subarray(i * plain.vertices * 3, (i + 1) * plain.vertices * 3)),
      1e-12,
      `frame ${i}`,
    );
  }
  const bytes = encodeSolverInput(input);
  const tail = new TextDecoder().decode(
    bytes.subarray(bytes.length - 12 - (20 + 4 * PROP_POINTS), bytes.length - 8 - (20 + 4 * PROP_POINTS)),
  );
  assert.equal(tail, 'PROP');
  assert.equal(
    encodeSolverInput(plain).length + 8 + 12 + 20 + 4 * PROP_POINTS + PROP_POINTS * (3 * 8 * input.frames + 4),
    bytes.length,
  );
  // the box read from its GLB (a mesh): 32 points over its hull, the hull's 6 planes in the section
  scene.props = [readPropFile(writePropGLB(props[0]), 'box.glb', { fps: 30 })];
  const mesh = buildSolverInput(scene, { fps: 30 });
  const n = mesh.props[0].points.length;
  assert.equal(n, 32);
  assert.equal(mesh.props[0].hull.length, 6 * 4);
  assert.equal(mesh.vertices, plain.vertices + n);
  assert.equal(
    encodeSolverInput(mesh).length,
    encodeSolverInput(plain).length + 8 + 12 + 20 + 4 * n + 6 * 32 + n * (3 * 8 * mesh.frames + 4),
  );
});

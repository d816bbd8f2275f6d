// A mesh prop's shape (issue 18, core/scene/prop-shape.js): the Blender stool (a 12-sided
// cylinder, tests/fixtures/props) gets its box's 8 corners then points spread over its hull by
// farthest-point sampling, and its hull as 14 planes in box fractions that hold every vertex; a flat
// mesh keeps its box; a share carries the shape and checks it.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { readPropFile } from '../formats/prop-file.js';
import { fbxProp } from '../formats/prop-fbx.js';
import { MESH_SAMPLE_POINTS, boxCorners, meshShape } from '../scene/prop-shape.js';
import { propPoints } from '../scene/prop.js';
import { propsFromShare, sharedProps } from '../share/share-props.js';

const DIR = path.join(path.dirname(fileURLToPath(import.meta.url)), '../../tests/fixtures/props');
const bytes = fs.readFileSync(path.join(DIR, 'stool.fbx'));

// a . s - b for the point x (local metres) and each plane; s its box fractions
function residuals(prop, x) {
  const s = [0, 1, 2].map((k) => (x[k] - prop.box.min[k]) / (prop.box.max[k] - prop.box.min[k]));
  const out = [];
  for (let j = 0; j < prop.hull.length; j += 4)
    out.push(prop.hull[j] * s[0] + prop.hull[j + 1] * s[1] + prop.hull[j + 2] * s[2] - prop.hull[j + 3]);
  return out;
}

test('the stool: 8 corners then points on its hull, 14 planes holding every vertex', () => {
  const prop = readPropFile(bytes, 'stool.fbx');
  const { vertices } = fbxProp(bytes, 'stool.fbx');
  assert.equal(prop.hull.length / 4, 14, '12 sides, a top and a bottom');
  assert.equal(prop.samples.length / 3, MESH_SAMPLE_POINTS);
  assert.deepEqual(Array.from(prop.samples.subarray(0, 24)), boxCorners(prop.box), 'the corners first');
  assert.equal(propPoints(prop), prop.samples, 'the solver input uses them');
  for (let i = 0; i < vertices.length; i += 3) {
    const worst = Math.max(...residuals(prop, vertices.subarray(i, i + 3)));
    assert.ok(worst < 1e-6, `vertex ${i / 3} outside the hull by ${worst}`);
  }
  for (let i = 24; i < prop.samples.length; i += 3) {
    const worst = Math.max(...residuals(prop, prop.samples.subarray(i, i + 3)));
    assert.ok(Math.abs(worst) < 1e-6, `sample ${i / 3} is ${worst} off the hull's surface`);
  }
  // spread: no two of the hull's samples closer than 5 cm (the stool is 40 x 45 cm)
  let closest = Infinity;
  for (let i = 24; i < prop.samples.length; i += 3)
    for (let j = i + 3; j < prop.samples.length; j += 3)
      closest = Math.min(closest, Math.hypot(...[0, 1, 2].map((k) => prop.samples[i + k] - prop.samples[j + k])));
  assert.ok(closest > 0.05, `closest samples ${closest} m apart`);
});

test('a flat mesh (a wall drawn as a plane) keeps its box; a box mesh gets the 6 planes of its box', () => {
  const flat = Float64Array.from([0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0]);
  assert.equal(meshShape(flat, { min: [0, 0, -0.01], max: [1, 1, 0.01] }), null);
  const box = { min: [-0.2, -0.1, -0.3], max: [0.2, 0.1, 0.3] };
  const shape = meshShape(Float64Array.from(boxCorners(box)), box);
  assert.equal(shape.hull.length / 4, 6);
  assert.equal(shape.samples.length / 3, MESH_SAMPLE_POINTS);
});

test("a share carries a mesh prop's samples and hull, and refuses broken ones", () => {
  const prop = readPropFile(bytes, 'stool.fbx');
  const [back] = propsFromShare(JSON.parse(JSON.stringify(sharedProps([prop]))), 1);
  // (JSON writes -0 as 0: the values, not their signs of zero)
  assert.ok(
    back.samples.every((v, i) => v === prop.samples[i]),
    'the same samples',
  );
  assert.ok(back.hull.every((v, i) => v === prop.hull[i]) && back.hull.length === prop.hull.length, 'the same hull');
  const [json] = sharedProps([prop]);
  assert.throws(() => propsFromShare([{ ...json, samples: [1, 2] }], 1), /prop 1 has broken sample points/);
  assert.throws(() => propsFromShare([{ ...json, hull: [1, 2, 3] }], 1), /prop 1 has a broken hull/);
});

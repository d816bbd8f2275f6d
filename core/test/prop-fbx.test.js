// FBX props (issue 18): the Blender-made fixtures (scripts/make-prop-fixtures.sh) read by the same
// prop reader as GLB and BVH. The reader's world vertices are compared with Blender's own
// (props.json, written by Blender from its scene, not by this reader) at every frame; the ASCII
// rewrite of the crate reads as the binary does; bad files give a FormatError naming the file and
// saying what is wrong (no TypeError from inside the loader).
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { readPropFile } from '../formats/prop-file.js';
import { fbxProp } from '../formats/prop-fbx.js';
import { FormatError } from '../formats/errors.js';
import { transformPoints } from '../scene/prop.js';

const DIR = path.join(path.dirname(fileURLToPath(import.meta.url)), '../../tests/fixtures/props');
const facts = JSON.parse(fs.readFileSync(path.join(DIR, 'props.json'), 'utf8'));
const read = (file) => readPropFile(fs.readFileSync(path.join(DIR, file)), file, { fps: 30 });
// the reader's mesh vertices (readPropFile keeps only the samples and hull made from them)
const readMesh = (file) => fbxProp(fs.readFileSync(path.join(DIR, file)), file, { fps: 30 });
const MATCH_M = 1e-4; // float32 keys and vertices in the file; Blender's positions rounded to 1e-6

/** the worst distance from a Blender vertex to the nearest of the reader's, over every frame */
function worstVertex(prop, frames) {
  let worst = 0;
  frames.forEach((verts, f) => {
    const w = transformPoints(prop.pose.subarray(f * 12, f * 12 + 12), prop.vertices);
    for (const v of verts) {
      let best = Infinity;
      for (let i = 0; i < w.length; i += 3)
        best = Math.min(best, Math.hypot(w[i] - v[0], w[i + 1] - v[1], w[i + 2] - v[2]));
      worst = Math.max(worst, best);
    }
  });
  return worst;
}

for (const file of ['crate.fbx', 'crate-ascii.fbx']) {
  test(`${file}: an animated mesh node is a moving prop on Blender's vertices at every frame`, () => {
    const prop = read(file);
    const { frames } = facts['crate.fbx'];
    assert.equal(prop.source.format, 'fbx');
    assert.equal(prop.kind, 'moving');
    assert.equal(prop.frameCount, frames.length);
    const mesh = readMesh(file);
    assert.equal(mesh.vertices.length / 3, 8, 'a cube: 8 welded vertices');
    const size = [0, 1, 2].map((k) => prop.box.max[k] - prop.box.min[k]).sort();
    assert.deepEqual(
      size.map((v) => v.toFixed(4)),
      ['0.3000', '0.4000', '0.5000'],
    );
    const worst = worstVertex(mesh, frames);
    assert.ok(worst < MATCH_M, `worst vertex ${worst} m`);
    // the motion: carried 1.16 m (Blender: (0, -1, 0.6) -> (1, -0.5, 0.9)) and turned a quarter
    const first = prop.pose.subarray(0, 12),
      last = prop.pose.subarray((prop.frameCount - 1) * 12);
    const moved = Math.hypot(...[9, 10, 11].map((k) => last[k] - first[k]));
    assert.ok(Math.abs(moved - Math.hypot(1, 0.5, 0.3)) < 1e-4, `carried ${moved} m`);
    let trace = 0; // trace of R_last R_first^T
    for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) trace += last[3 * r + c] * first[3 * r + c];
    const turn = (Math.acos(Math.min(1, (trace - 1) / 2)) * 180) / Math.PI;
    assert.ok(Math.abs(turn - 90) < 0.01, `turned ${turn} degrees`);
  });
}

test('the ASCII crate reads as the binary one', () => {
  const a = read('crate.fbx'),
    b = read('crate-ascii.fbx');
  assert.equal(a.frameCount, b.frameCount);
  a.pose.forEach((v, i) => assert.ok(Math.abs(v - b.pose[i]) < 1e-6, `pose[${i}] ${v} vs ${b.pose[i]}`));
});

test('stool.fbx: a static mesh is a fixed prop, placed as Blender placed it', () => {
  const prop = read('stool.fbx');
  assert.equal(prop.kind, 'fixed');
  assert.equal(prop.frameCount, 1);
  const mesh = readMesh('stool.fbx');
  assert.equal(mesh.vertices.length / 3, 24, 'a 12-sided cylinder');
  const worst = worstVertex(mesh, facts['stool.fbx'].frames);
  assert.ok(worst < MATCH_M, `worst vertex ${worst} m`);
});

test('bad FBX props: a clear message naming the file, never a crash', () => {
  const bad = (bytes, file, pattern) =>
    assert.throws(
      () => readPropFile(bytes, file),
      (e) => e instanceof FormatError && e.message.startsWith(`${file}: `) && pattern.test(e.message),
    );
  bad(fs.readFileSync(path.join(DIR, 'no-mesh.fbx')), 'no-mesh.fbx', /has no mesh to use as a prop/);
  const crate = fs.readFileSync(path.join(DIR, 'crate.fbx'));
  bad(crate.subarray(0, crate.length >> 1), 'cut.fbx', /damaged|not a readable FBX|cut off/);
  bad(new TextEncoder().encode('this is not an FBX at all'), 'text.fbx', /not a readable FBX|not an FBX/);
  bad(new Uint8Array(0), 'empty.fbx', /not a readable FBX|empty/);
});

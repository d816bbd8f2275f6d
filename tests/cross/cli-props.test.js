// Props in the interaction mesh (issue 18), through the duet CLI on the scenes the project's own
// generator makes (scripts/make-prop-scenes.mjs: a two-person carry of a box, a person sitting on
// a stool, a hand on a wall), each at +20 % and -20 %: the props' contact points keep their
// distances within a third of the naive retarget's change, no capsule goes deeper into a prop than
// in the input, a fixed prop does not move, a moving prop stays rigid within 0.1 %; the written
// files carry the props (GLB node, one-root BVH for the moving box) and read back.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { repoRoot } from '../data-dir.js';
import { readPropFile } from '../../core/formats/prop-file.js';

const data = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-props-'));
const made = spawnSync(process.execPath, [path.join(repoRoot, 'scripts/make-prop-scenes.mjs'), data], {
  encoding: 'utf8',
});
const cli = (args) => spawnSync(process.execPath, [path.join(repoRoot, 'bin/duet.js'), ...args], { encoding: 'utf8' });
const CASES = {
  carry: { people: ['carrier-a.bvh', 'carrier-b.bvh'], props: ['box.glb'] },
  lean: { people: ['reacher-a.bvh', 'reacher-b.bvh'], props: ['load.glb'] },
  sit: { people: ['sitter.bvh'], props: ['stool.glb:fixed'] },
  wall: { people: ['leaner.bvh'], props: ['wall.glb:fixed'] },
};

function retarget(name, scale, extra = [], { props = true } = {}) {
  const c = CASES[name];
  const out = fs.mkdtempSync(path.join(os.tmpdir(), `duet-props-${name}-`));
  const report = path.join(out, 'report.json');
  const args = [
    'retarget',
    ...c.people.map((f) => path.join(data, f)),
    ...(props ? c.props.flatMap((p) => ['--prop', path.join(data, p)]) : []),
    '--scale',
    c.people.map(() => scale).join(','),
    '--out',
    out,
    '--report',
    report,
    '--engine',
    'native',
    '--quiet',
    ...extra,
  ];
  const r = cli(args);
  assert.equal(r.status, 0, r.stderr);
  return { out, report: JSON.parse(fs.readFileSync(report, 'utf8')) };
}

test('the generator writes the three scenes', () => {
  assert.equal(made.status, 0, made.stderr);
  for (const c of Object.values(CASES))
    for (const f of [...c.people, ...c.props]) assert.ok(fs.existsSync(path.join(data, f.split(':')[0])), f);
});

for (const name of Object.keys(CASES))
  for (const scale of [1.2, 0.8]) {
    test(`${name} at ${scale}: contacts kept, no deeper capsule, fixed props still, moving props rigid`, () => {
      const { report } = retarget(name, scale);
      const r = report.props.result,
        n = report.props.naive;
      assert.ok(r.contactPairs > 0, 'the scene has prop contacts');
      assert.ok(
        r.contactChangeMm <= n.contactChangeMm / 3,
        `contact change ${r.contactChangeMm} mm, naive ${n.contactChangeMm} mm`,
      );
      assert.ok(
        r.penetrationMaxMm <= r.referencePenetrationMaxMm + 0.5,
        `deepest capsule in a prop ${r.penetrationMaxMm} mm, input ${r.referencePenetrationMaxMm} mm`,
      );
      assert.ok(r.fixedDisplacementMaxMm < 1e-6, `a fixed prop moved ${r.fixedDisplacementMaxMm} mm`);
      assert.ok(r.rigidityMaxPct <= 0.1, `rigidity ${r.rigidityMaxPct} %`);
    });
  }

test('the carried box is exported as a GLB node and a one-root BVH that read back as the solved motion', () => {
  const { out, report } = retarget('carry', 1.2, ['--export-fps', '30']);
  const glb = readPropFile(fs.readFileSync(path.join(out, 'box.glb')), 'box.glb', { fps: 30 });
  const bvh = readPropFile(fs.readFileSync(path.join(out, 'box.bvh')), 'box.bvh', { fps: 30 });
  assert.equal(glb.frameCount, report.frames);
  assert.equal(bvh.frameCount, report.frames);
  const input = readPropFile(fs.readFileSync(path.join(data, 'box.glb')), 'box.glb', { fps: 30 });
  let moved = 0,
    apart = 0;
  for (let f = 0; f < glb.frameCount; f++) {
    // the box's centre: the GLB's node origin; the BVH's root sits on the box's min corner
    const c = (p) =>
      [0, 1, 2].map(
        (r) =>
          p.pose[f * 12 + 9 + r] +
          [0, 1, 2].reduce((s, k) => s + p.pose[f * 12 + 3 * r + k] * 0.5 * (p.box.min[k] + p.box.max[k]), 0),
      );
    const a = c(glb),
      b = c(bvh),
      i = c(input);
    apart = Math.max(apart, Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
    moved = Math.max(moved, Math.hypot(a[0] - i[0], a[1] - i[1], a[2] - i[2]));
  }
  assert.ok(apart < 1e-3, `GLB and BVH disagree by ${apart} m`);
  assert.ok(moved > 0.005, `the solved box moved with the larger carriers (${moved} m)`);
});

test('a bad --prop is a clear error', () => {
  const one = path.join(data, 'sitter.bvh');
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-props-bad-'));
  let r = cli([
    'retarget',
    one,
    '--prop',
    `${path.join(data, 'stool.glb')}:wobbly`,
    '--out',
    out,
    '--engine',
    'native',
  ]);
  assert.notEqual(r.status, 0);
  assert.match(r.stderr, /unknown option 'wobbly'/);
  r = cli(['retarget', one, '--prop', one, '--out', out, '--engine', 'native']);
  assert.notEqual(r.status, 0);
  assert.match(r.stderr, /single root joint/);
  r = cli(['retarget', one, '--prop', path.join(data, 'missing.glb'), '--out', out, '--engine', 'native']);
  assert.match(r.stderr, /no such file/);
});

test('an FBX prop (the Blender-made crate) joins a retarget; an FBX with no mesh: a clear error, no output', () => {
  const fixtures = path.join(repoRoot, 'tests/fixtures/props');
  const one = path.join(data, 'sitter.bvh');
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-props-fbx-'));
  const report = path.join(out, 'report.json');
  let r = cli([
    'retarget',
    one,
    '--prop',
    path.join(fixtures, 'crate.fbx'),
    '--out',
    out,
    '--report',
    report,
    '--engine',
    'native',
    '--quiet',
  ]);
  assert.equal(r.status, 0, r.stderr);
  const got = JSON.parse(fs.readFileSync(report, 'utf8'));
  assert.deepEqual(
    got.props.list.map((p) => [p.name, p.kind]),
    [['crate', 'moving']],
  );
  assert.ok(fs.existsSync(path.join(out, 'crate.glb')), 'the crate exported as a GLB');
  const bad = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-props-fbx-bad-'));
  r = cli(['retarget', one, '--prop', path.join(fixtures, 'no-mesh.fbx'), '--out', bad, '--engine', 'native']);
  assert.notEqual(r.status, 0);
  assert.match(r.stderr, /no-mesh\.fbx.*has no mesh to use as a prop/);
  assert.deepEqual(fs.readdirSync(bad), [], 'nothing written');
});

// The paper's section 6.4 on the lean (the carry with the hips pushed back to the heels): at 10 %
// larger, balance off, the load pulls each centre of gravity off the support polygon; balance on, at
// its default weight (20, tuned on this case by bench:props), it stays over it on every frame, with the load and
// without it (without the load the solve already keeps it there: the load is what strains it).
test('lean at 1.1 with the load: off balance without the term, balanced on every frame with it', () => {
  const off = retarget('lean', 1.1).report.balance;
  assert.equal(off.input.supportedShare, 1, 'the input is balanced on every frame');
  assert.ok(off.result.supportedShare < 0.95, `balance off: ${off.result.supportedShare} supported`);
  assert.ok(off.result.worstMm > 5, `balance off: worst ${off.result.worstMm} mm`);
  const on = retarget('lean', 1.1, ['--balance']).report.balance;
  assert.equal(
    on.result.supportedShare,
    1,
    `balance on: ${on.result.supportedShare} supported, worst ${on.result.worstMm} mm`,
  );
});

test('lean at 1.1 without the load: balanced on every frame with the term', (t) => {
  const off = retarget('lean', 1.1, [], { props: false }).report.balance;
  t.diagnostic(`balance off: ${off.result.supportedShare} supported, worst ${off.result.worstMm} mm`);
  const on = retarget('lean', 1.1, ['--balance'], { props: false }).report.balance;
  assert.equal(
    on.result.supportedShare,
    1,
    `balance on: ${on.result.supportedShare} supported, worst ${on.result.worstMm} mm`,
  );
});

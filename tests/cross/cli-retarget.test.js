// The duet CLI end to end on a CMU take: BVH files that read back with the scaled bone
// lengths, a report with every field, and clear one-line errors for bad input.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { parseBVH } from '../../core/formats/bvh.js';
import { DEFAULT_WEIGHTS } from '../../core/editor/document.js';
import { cmuTakes, repoRoot } from '../data-dir.js';

const [A, B] = cmuTakes()[0];
const cli = (args) => spawnSync(process.execPath, [path.join(repoRoot, 'bin/duet.js'), ...args], { encoding: 'utf8' });

test('duet retarget writes scaled BVH files and a full report', () => {
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-cli-'));
  const report = path.join(out, 'report.json');
  const r = cli([
    'retarget',
    A,
    B,
    '--scale',
    '1.1,0.9',
    '--end',
    '240',
    '--out',
    out,
    '--report',
    report,
    '--threads',
    '2',
  ]);
  assert.equal(r.status, 0, r.stderr);
  assert.match(r.stderr, /duet: 2 characters, 61 frames at 30 fps/);
  const rep = JSON.parse(fs.readFileSync(report, 'utf8'));
  for (const k of [
    'method',
    'solver',
    'weights',
    'engine',
    'threads',
    'frames',
    'fps',
    'characters',
    'keyframes',
    'iterations',
    'metrics',
    'naive',
    'timing',
  ])
    assert.ok(k in rep, k);
  for (const k of [
    'boneErrorPct',
    'jointVelocityDiff',
    'jointVelocityUnit',
    'contactErrorMm',
    'penetrationMaxMm',
    'penetrationFrames',
    'footSlideMm',
    'laplacianEnergy',
    'exportMaxDeviationMm',
  ])
    assert.ok(k in rep.metrics, k);
  for (const k of ['preprocessMs', 'keyframesMs', 'lv0Ms', 'lv1Ms', 'totalMs', 'lv1MsPerFrameIteration'])
    assert.ok(k in rep.timing, k);
  assert.equal(rep.frames, 61); // frames 0..240 at 120 fps -> 30 fps
  assert.equal(rep.solver, 'lg');
  // per character and frame, consistent with the per-character means
  const perFrame = rep.metrics.boneErrorPctPerCharacterPerFrame;
  assert.equal(perFrame.length, 2);
  perFrame.forEach((series, c) => {
    assert.equal(series.length, 61);
    const mean = series.reduce((a, b) => a + b, 0) / series.length;
    assert.ok(
      Math.abs(mean - rep.metrics.boneErrorPctPerCharacter[c]) < 1e-6,
      `character ${c}: ${mean} vs ${rep.metrics.boneErrorPctPerCharacter[c]}`,
    );
  });
  // the editor starts from the solver's own defaults (one set of defaults, checked here)
  for (const [k, v] of Object.entries(DEFAULT_WEIGHTS)) assert.equal(rep.weights[k], v, `weight ${k}`);
  assert.ok(rep.metrics.contactErrorMm < rep.naive.contactErrorMm, 'contacts kept better than naive');
  // planted feet follow the scaled input foot: they slide no more than it does (scaled)
  assert.ok(
    rep.metrics.footSlideMaxMm <= 1.1 * rep.fidelity.inputFootSlideMaxMm + 0.5,
    `planted feet slide ${rep.metrics.footSlideMaxMm} mm`,
  );
  const src = [A, B].map((f) => parseBVH(fs.readFileSync(f, 'utf8')));
  rep.characters.forEach((c, i) => {
    const back = parseBVH(fs.readFileSync(path.join(out, `${c.name}.bvh`), 'utf8'));
    assert.equal(back.frameCount, 241, "the capture's frames 0..240 at its own rate");
    assert.equal(back.frameTime, src[i].frameTime);
    back.joints.forEach((j, k) => {
      const want = Math.hypot(...src[i].joints[k].offset) * (j.parent < 0 ? 1 : c.scale);
      const got = Math.hypot(...j.offset);
      assert.ok(Math.abs(got - want) <= 1e-6 * Math.max(1, want), `${j.name}: ${got} vs ${want}`);
    });
  });
});

test('duet retarget --solver gn: Gauss-Newton iterations reach a lower bone error than local-global ones', () => {
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-cli-gn-'));
  const run = (solver) => {
    const report = path.join(out, `${solver}.json`);
    const r = cli([
      'retarget',
      A,
      B,
      '--scale',
      '1.2,0.8',
      '--end',
      '120',
      '--method',
      'sp',
      '--iterations',
      '6',
      '--solver',
      solver,
      '--engine',
      'native',
      '--out',
      out,
      '--report',
      report,
      '--quiet',
    ]);
    assert.equal(r.status, 0, r.stderr);
    return JSON.parse(fs.readFileSync(report, 'utf8'));
  };
  const gn = run('gn'),
    lg = run('lg');
  assert.equal(gn.solver, 'gn');
  assert.equal(gn.stats.sp.length, 6);
  assert.ok(
    gn.metrics.boneErrorPct < lg.metrics.boneErrorPct,
    `GN ${gn.metrics.boneErrorPct} % vs LG ${lg.metrics.boneErrorPct} %`,
  );
  assert.ok(
    gn.stats.sp.every((s, i) => i === 0 || s.ms > gn.stats.sp[i - 1].ms),
    'per-iteration times grow',
  );
  const bad = cli(['retarget', A, B, '--solver', 'newton', '--out', out]);
  assert.notEqual(bad.status, 0);
  assert.match(bad.stderr, /--solver must be lg or gn/);
});

test('duet retarget --print-plants lists each foot phase', () => {
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-plants-'));
  const r = cli(['retarget', A, B, '--scale', '1.1,0.9', '--end', '240', '--out', out, '--print-plants', '--quiet']);
  assert.equal(r.status, 0, r.stderr);
  const lines = r.stdout
    .trim()
    .split('\n')
    .filter((l) => l.startsWith('plant '));
  assert.ok(lines.length >= 2, r.stdout);
  for (const l of lines)
    assert.match(l, /^plant \S+ (Left|Right)(Foot|ToeBase): frames \d+-\d+ \(\d+\.\d\d-\d+\.\d\d s\)$/);
});

test('the wasm and native engines give the same retargeted motion', () => {
  const outs = ['wasm', 'native'].map((engine) => {
    const out = fs.mkdtempSync(path.join(os.tmpdir(), `duet-${engine}-`));
    const r = cli([
      'retarget',
      A,
      B,
      '--scale',
      '1.15,0.85',
      '--end',
      '300',
      '--out',
      out,
      '--report',
      path.join(out, 'r.json'),
      '--engine',
      engine,
      '--threads',
      engine === 'wasm' ? '2' : '1',
      '--quiet',
    ]);
    assert.equal(r.status, 0, r.stderr);
    return out;
  });
  const [w, n] = outs.map((o) => JSON.parse(fs.readFileSync(path.join(o, 'r.json'), 'utf8')));
  assert.equal(w.engine, 'wasm');
  assert.equal(n.engine, 'native');
  assert.deepEqual(w.keyframes, n.keyframes);
  for (const k of ['boneErrorPct', 'contactErrorMm', 'laplacianEnergy', 'jointVelocityDiff']) {
    assert.ok(
      Math.abs(w.metrics[k] - n.metrics[k]) <= 1e-9 * Math.max(1, Math.abs(n.metrics[k])),
      `${k}: ${w.metrics[k]} vs ${n.metrics[k]}`,
    );
  }
  for (const c of w.characters) {
    const a = parseBVH(fs.readFileSync(path.join(outs[0], `${c.name}.bvh`), 'utf8'));
    const b = parseBVH(fs.readFileSync(path.join(outs[1], `${c.name}.bvh`), 'utf8'));
    let worst = 0;
    for (let i = 0; i < a.motion.length; i++) worst = Math.max(worst, Math.abs(a.motion[i] - b.motion[i]));
    assert.ok(worst <= 2e-6, `${c.name}: channels differ by ${worst}`);
  }
});

test('duet retarget opens a two-skeleton FBX like two BVH files', () => {
  const fbx = path.join(repoRoot, 'tests/fixtures/fbx/demo-duet.fbx');
  const bvh = ['demo-lead.bvh', 'demo-follow.bvh'].map((f) => path.join(repoRoot, 'tests/fixtures/fbx', f));
  const outs = [[fbx], bvh].map((inputs) => {
    const out = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-fbx-'));
    const r = cli([
      'retarget',
      ...inputs,
      '--scale',
      '1.1,0.9',
      '--out',
      out,
      '--report',
      path.join(out, 'r.json'),
      '--quiet',
    ]);
    assert.equal(r.status, 0, r.stderr);
    return JSON.parse(fs.readFileSync(path.join(out, 'r.json'), 'utf8'));
  });
  const [fromFbx, fromBvh] = outs;
  assert.equal(fromFbx.characters.length, 2);
  assert.equal(fromFbx.frames, fromBvh.frames);
  // the same motion in, the same retargeting out (FBX positions match the BVH within 1 mm). This
  // take's Lv0 is above the bone error bar and runs 20 iterations, over which Anderson-accelerated
  // local-global turns the 1 mm into 0.942 vs 0.921 % (measured; plain Lv0 20 without the bar
  // gives the same pair, Lv0 10 1.1290 vs 1.1292 %)
  assert.ok(
    Math.abs(fromFbx.metrics.boneErrorPct - fromBvh.metrics.boneErrorPct) < 0.05,
    `${fromFbx.metrics.boneErrorPct} vs ${fromBvh.metrics.boneErrorPct}`,
  );
  assert.ok(Math.abs(fromFbx.naive.contactErrorMm - fromBvh.naive.contactErrorMm) < 1);
});

test('duet retarget --take chooses an FBX animation stack', () => {
  const fbx = path.join(repoRoot, 'tests/fixtures/fbx/demo-lead-takes-zup.fbx');
  const info = spawnSync(process.execPath, [path.join(repoRoot, 'bin/duet.js'), 'info', fbx], { encoding: 'utf8' });
  assert.match(info.stdout, /takes 0: .* \(read\), 1: .*reversed/);
  const motion = ['0', '1'].map((take) => {
    const out = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-take-'));
    const r = cli(['retarget', fbx, '--take', take, '--out', out, '--quiet']);
    assert.equal(r.status, 0, r.stderr);
    return parseBVH(fs.readFileSync(path.join(out, 'demo-lead.bvh'), 'utf8'));
  });
  // the second take is the first played backwards: its first frame is the first take's last
  const C = motion[0].channelCount,
    F = motion[0].frameCount;
  let worst = 0;
  for (let k = 0; k < 3; k++)
    worst = Math.max(worst, Math.abs(motion[1].motion[k] - motion[0].motion[(F - 1) * C + k]));
  assert.ok(worst < 0.02, `root position differs by ${worst}`);
  const bad = cli(['retarget', fbx, '--take', 'nosuch', '--out', '/tmp/x']);
  assert.equal(bad.status, 1);
  assert.match(bad.stderr, /no take "nosuch" \(takes: /);
});

test('duet retarget: bad arguments and unreadable files give one clear line', () => {
  // exit code 2: the command line cannot be run as given; 1: an input or output is bad
  const cases = [
    [['retarget', A, B, '--scale', '1.1', '--out', '/tmp/x'], /--scale needs 2 values/, 2],
    [['retarget', A, B, '--scale', 'big,0.9', '--out', '/tmp/x'], /--scale must be a number/, 2],
    [['retarget', A, B, '--out', '/tmp/x', '--method', 'fast'], /--method must be mr or sp/, 2],
    [['retarget', A, B], /--out DIR is required/, 2],
    [['retarget', '--out', '/tmp/x'], /name at least one clip/, 2],
    [['retarget', '/nonexistent.bvh', '--out', '/tmp/x'], /\/nonexistent\.bvh: cannot read: no such file/, 1],
    [['retarget', os.tmpdir(), '--out', '/tmp/x'], /: cannot read: is a folder, not a clip file/, 1],
    [['retarget', A, B, '--out', '/tmp/x', '--bogus'], /unknown option --bogus/, 2],
    [['frobnicate'], /unknown command 'frobnicate'/, 2],
  ];
  for (const [args, message, status] of cases) {
    const r = cli(args);
    assert.equal(r.status, status, `${args.join(' ')}: ${r.stderr}`);
    assert.match(r.stderr, message);
    assert.ok(r.stderr.trim().split('\n').length <= 12, 'short message, no stack trace');
    assert.doesNotMatch(r.stderr, /at .*\.js:\d+/);
  }
  const bad = path.join(os.tmpdir(), 'duet-bad.bvh');
  fs.writeFileSync(bad, 'HIERARCHY\nROOT Hips\n{\nOFFSET 0 0\n');
  const r = cli(['retarget', bad, '--out', '/tmp/x']);
  assert.equal(r.status, 1);
  assert.match(r.stderr, /duet-bad\.bvh:5: expected an OFFSET z value/);
});

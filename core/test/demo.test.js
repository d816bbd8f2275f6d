// Tests for the synthetic demo scene (core/demo) and scripts/make-demo.mjs.
// Run: node --test core/test/demo.test.js

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { makeDemoScene } from '../demo/make-demo-scene.js';
import { DEMO_CREDIT, DEMO_PAIR } from '../demo/demo-defaults.js';
import { parseBVH, writeBVH } from '../formats/bvh.js';
import { forwardKinematics } from '../scene/fk.js';

const repo = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const scene = makeDemoScene();
const [lead, follow] = scene.characters;

// ---- helpers --------------------------------------------------------------------------------
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const len = (a) => Math.hypot(a[0], a[1], a[2]);
const norm = (a) => {
  const l = len(a);
  return [a[0] / l, a[1] / l, a[2] / l];
};
const add = (a, b, s = 1) => [a[0] + b[0] * s, a[1] + b[1] * s, a[2] + b[2] * s];
function segDist(p, a, b) {
  const ab = sub(b, a),
    l2 = dot(ab, ab);
  const t = l2 > 0 ? Math.max(0, Math.min(1, dot(sub(p, a), ab) / l2)) : 0;
  return len(sub(p, add(a, ab, t)));
}
const idx = (c, name) => {
  const i = c.joints.findIndex((j) => j.name === name);
  assert.ok(i >= 0, `no joint ${name}`);
  return i;
};

/** Per frame: positions[j] = [x,y,z] in metres, and world rotations (row-major 9 per joint). */
function track(c) {
  const J = c.joints.length;
  const frames = [];
  for (let f = 0; f < c.frameCount; f++) {
    const R = new Float64Array(9 * J);
    const P = forwardKinematics(c, f, undefined, R);
    frames.push({
      p: c.joints.map((_, j) => [P[3 * j] * c.unitMeters, P[3 * j + 1] * c.unitMeters, P[3 * j + 2] * c.unitMeters]),
      R,
    });
  }
  return frames;
}
const T = new Map([
  [lead, track(lead)],
  [follow, track(follow)],
]);
const partnerOf = (c) => (c === lead ? follow : lead);
const bones = (c) => c.joints.map((j, i) => [j.parent, i]).filter(([p]) => p >= 0);
/** Height of a character: top of the head over the feet in the offsets-only rest pose. */
function restHeight(c) {
  const P = forwardKinematics({ ...c, motion: new Float64Array(c.channelCount), frameCount: 1 }, 0);
  let lo = Infinity,
    hi = -Infinity;
  for (let j = 0; j < c.joints.length; j++) {
    lo = Math.min(lo, P[3 * j + 1]);
    hi = Math.max(hi, P[3 * j + 1]);
  }
  return hi - lo;
}
const fraction = (n, d) => n / d;

// The CMU hierarchy (joint -> parent), End Sites named <parent>_End.
const CMU_PARENTS = {
  Hips: null,
  LHipJoint: 'Hips',
  LeftUpLeg: 'LHipJoint',
  LeftLeg: 'LeftUpLeg',
  LeftFoot: 'LeftLeg',
  LeftToeBase: 'LeftFoot',
  LeftToeBase_End: 'LeftToeBase',
  RHipJoint: 'Hips',
  RightUpLeg: 'RHipJoint',
  RightLeg: 'RightUpLeg',
  RightFoot: 'RightLeg',
  RightToeBase: 'RightFoot',
  RightToeBase_End: 'RightToeBase',
  LowerBack: 'Hips',
  Spine: 'LowerBack',
  Spine1: 'Spine',
  Neck: 'Spine1',
  Neck1: 'Neck',
  Head: 'Neck1',
  Head_End: 'Head',
  LeftShoulder: 'Spine1',
  LeftArm: 'LeftShoulder',
  LeftForeArm: 'LeftArm',
  LeftHand: 'LeftForeArm',
  LeftFingerBase: 'LeftHand',
  LeftHandIndex1: 'LeftFingerBase',
  LeftHandIndex1_End: 'LeftHandIndex1',
  LThumb: 'LeftHand',
  LThumb_End: 'LThumb',
  RightShoulder: 'Spine1',
  RightArm: 'RightShoulder',
  RightForeArm: 'RightArm',
  RightHand: 'RightForeArm',
  RightFingerBase: 'RightHand',
  RightHandIndex1: 'RightFingerBase',
  RightHandIndex1_End: 'RightHandIndex1',
  RThumb: 'RightHand',
  RThumb_End: 'RThumb',
};

// ---- structure --------------------------------------------------------------------------------
test('two characters, 6-10 s at 30 fps, metres, no rest frame', () => {
  assert.equal(scene.characters.length, 2);
  assert.deepEqual(
    scene.characters.map((c) => c.name),
    ['Lead', 'Follow'],
  );
  assert.equal(scene.fps, 30);
  const seconds = scene.frameCount / scene.fps;
  assert.ok(seconds >= 6 && seconds <= 10, `duration ${seconds} s`);
  for (const c of scene.characters) {
    assert.equal(c.frameCount, scene.frameCount);
    assert.equal(c.unitMeters, 1);
    assert.equal(c.restFrame, null);
    assert.ok(Math.abs(c.frameTime - 1 / 30) < 1e-12);
    assert.equal(c.motion.length, c.frameCount * c.channelCount);
    assert.ok(c.motion.every(Number.isFinite), 'all channel values finite');
    assert.deepEqual(c.source, { file: c === lead ? 'demo-lead.bvh' : 'demo-follow.bvh', format: 'bvh' });
  }
  assert.equal(makeDemoScene({ seconds: 6 }).frameCount, 180);
});

test('CMU joint names, hierarchy and channel layout', () => {
  for (const c of scene.characters) {
    const names = c.joints.map((j) => j.name);
    assert.deepEqual([...names].sort(), Object.keys(CMU_PARENTS).sort());
    for (const j of c.joints) {
      assert.equal(j.parent < 0 ? null : c.joints[j.parent].name, CMU_PARENTS[j.name], j.name);
      const want = j.isEndSite
        ? []
        : j.parent < 0
          ? ['Xposition', 'Yposition', 'Zposition', 'Zrotation', 'Yrotation', 'Xrotation']
          : ['Zrotation', 'Yrotation', 'Xrotation'];
      assert.deepEqual(j.channels, want, j.name);
      assert.equal(j.isEndSite, j.name.endsWith('_End'));
    }
    assert.equal(c.channelCount, 96);
  }
});

test('the written BVH parses back with parseBVH and gives the same world positions', () => {
  for (const c of scene.characters) {
    const text = writeBVH(c);
    const back = parseBVH(text, { file: c.source.file, unitMeters: 1 });
    assert.equal(back.frameCount, c.frameCount);
    assert.equal(back.restFrame, null, 'no frame mistaken for a rest pose');
    assert.deepEqual(
      back.joints.map((j) => j.name),
      c.joints.map((j) => j.name),
    );
    // default unit detection also picks metres
    assert.equal(parseBVH(text, { file: c.source.file }).unitMeters, 1);
    let worst = 0;
    for (let f = 0; f < c.frameCount; f++) {
      const a = forwardKinematics(c, f),
        b = forwardKinematics(back, f);
      for (let k = 0; k < a.length; k++) worst = Math.max(worst, Math.abs(a[k] - b[k]));
    }
    assert.ok(worst < 1e-4, `${c.name}: positions differ by up to ${worst} m`);
  }
});

test('bone lengths are constant over time', () => {
  for (const c of scene.characters) {
    for (const [p, j] of bones(c)) {
      const rest = len(c.joints[j].offset);
      for (const fr of T.get(c)) {
        const l = len(sub(fr.p[j], fr.p[p]));
        assert.ok(Math.abs(l - rest) < 1e-9, `${c.name} ${c.joints[j].name}: ${l} vs ${rest}`);
      }
    }
  }
});

test('the characters differ in size (about 1.80 m and 1.62 m)', () => {
  const hl = restHeight(lead),
    hf = restHeight(follow);
  assert.ok(Math.abs(hl - 1.8) < 0.03, `lead ${hl}`);
  assert.ok(Math.abs(hf - 1.62) < 0.03, `follow ${hf}`);
  // and while dancing: the Lead's head is clearly higher
  const head = (c, f) => T.get(c)[f].p[idx(c, 'Head_End')][1];
  for (let f = 0; f < scene.frameCount; f++) assert.ok(head(lead, f) - head(follow, f) > 0.08, `frame ${f}`);
});

// ---- feet -------------------------------------------------------------------------------------
test('feet stay on the ground (y = 0) most of the time and never go through it', () => {
  for (const c of scene.characters) {
    const toes = ['LeftToeBase', 'RightToeBase', 'LeftToeBase_End', 'RightToeBase_End'].map((n) => idx(c, n));
    let grounded = 0;
    for (const fr of T.get(c)) {
      const low = Math.min(...toes.map((j) => fr.p[j][1]));
      if (Math.abs(low) < 0.03) grounded++;
      for (const p of fr.p) assert.ok(p[1] > -0.005, `${c.name}: a joint below the floor (${p[1]})`);
    }
    assert.ok(fraction(grounded, c.frameCount) > 0.95, `${c.name}: grounded on ${grounded}/${c.frameCount} frames`);
  }
});

/** Foot plants: runs of >= 6 frames with the ball of the foot low (< 3 cm) and still (< 0.1 m/s). */
function footPlants(c, side) {
  const j = idx(c, `${side}ToeBase`);
  const fr = T.get(c);
  const plants = [];
  let run = null;
  for (let f = 1; f < fr.length; f++) {
    const p = fr[f].p[j],
      q = fr[f - 1].p[j];
    const speed = Math.hypot(p[0] - q[0], p[2] - q[2]) * scene.fps;
    const still = p[1] < 0.03 && speed < 0.1;
    if (still) {
      if (!run) run = { start: f, pos: p };
      run.end = f;
    }
    if (!still || f === fr.length - 1) {
      if (run && run.end - run.start + 1 >= 6) plants.push(run);
      if (!still) run = null;
    }
  }
  return plants;
}

test('foot-plant detection finds plants and at least one clear step per character', () => {
  for (const c of scene.characters) {
    let steps = 0;
    for (const side of ['Left', 'Right']) {
      const plants = footPlants(c, side);
      assert.ok(plants.length >= 2, `${c.name} ${side}: ${plants.length} plants`);
      for (let k = 1; k < plants.length; k++) {
        const a = plants[k - 1],
          b = plants[k];
        const moved = Math.hypot(b.pos[0] - a.pos[0], b.pos[2] - a.pos[2]);
        // the foot lifts between the plants
        const j = idx(c, `${side}Foot`);
        const lift =
          Math.max(
            ...T.get(c)
              .slice(a.end, b.start + 1)
              .map((fr) => fr.p[j][1]),
          ) - T.get(c)[a.end].p[j][1];
        if (moved > 0.08 && lift > 0.03) steps++;
      }
    }
    assert.ok(steps >= 1, `${c.name}: ${steps} steps`);
  }
});

// ---- contact and no interpenetration ------------------------------------------------------------
const HAND_JOINTS = (side) => [
  `${side}Hand`,
  `${side}HandIndex1`,
  `${side}HandIndex1_End`,
  side === 'Left' ? 'LThumb_End' : 'RThumb_End',
];

test("each hand rests within 8 cm of the partner's skeleton on most frames", () => {
  for (const c of scene.characters) {
    const o = partnerOf(c);
    const ob = bones(o).filter(([, j]) => len(o.joints[j].offset) > 0);
    for (const side of ['Left', 'Right']) {
      const hj = HAND_JOINTS(side).map((n) => idx(c, n));
      let near = 0;
      for (let f = 0; f < scene.frameCount; f++) {
        const P = T.get(c)[f].p,
          Q = T.get(o)[f].p;
        let best = Infinity;
        for (const h of hj) for (const [p, j] of ob) best = Math.min(best, segDist(P[h], Q[p], Q[j]));
        if (best < 0.08) near++;
      }
      assert.ok(
        fraction(near, scene.frameCount) > 0.9,
        `${c.name} ${side} hand near partner on ${near}/${scene.frameCount} frames`,
      );
    }
  }
});

/**
 * Torso of B as a capsule: the spine chain Hips-Spine-Spine1-Neck1 moved forward (the spine
 * joints sit near the back) by 4 cm x scale, radius 8 cm x scale; the head a sphere.
 */
function torsoAndHead(c, f) {
  const P = T.get(c)[f].p;
  const s = restHeight(c) / 1.8;
  const fwd = norm(cross(sub(P[idx(c, 'LeftUpLeg')], P[idx(c, 'RightUpLeg')]), [0, 1, 0]));
  const chain = ['Hips', 'Spine', 'Spine1', 'Neck1'].map((n) => add(P[idx(c, n)], fwd, 0.04 * s));
  const headC = add(P[idx(c, 'Head')], sub(P[idx(c, 'Head_End')], P[idx(c, 'Head')]), 0.5);
  return { chain, r: 0.08 * s, headC, headR: 0.09 * s };
}

test("no joint of one character is inside the other's torso or head", () => {
  for (const c of scene.characters) {
    const o = partnerOf(c);
    let worstTorso = Infinity,
      worstHead = Infinity;
    for (let f = 0; f < scene.frameCount; f++) {
      const { chain, r, headC, headR } = torsoAndHead(o, f);
      for (const p of T.get(c)[f].p) {
        for (let k = 1; k < chain.length; k++)
          worstTorso = Math.min(worstTorso, segDist(p, chain[k - 1], chain[k]) - r);
        worstHead = Math.min(worstHead, len(sub(p, headC)) - headR);
      }
    }
    assert.ok(worstTorso > 0.01, `${c.name} comes ${worstTorso} m into ${o.name}'s torso`);
    assert.ok(worstHead > 0.01, `${c.name} comes ${worstHead} m into ${o.name}'s head`);
    // and, as a plain check, nothing but the hands comes within 10 cm of the partner's spine joints' line
    for (let f = 0; f < scene.frameCount; f++) {
      const Q = T.get(o)[f].p;
      const spine = ['Hips', 'Spine', 'Spine1', 'Neck1'].map((n) => Q[idx(o, n)]);
      c.joints.forEach((j, ji) => {
        if (/Hand|Thumb|FingerBase/.test(j.name)) return;
        const p = T.get(c)[f].p[ji];
        for (let k = 1; k < spine.length; k++)
          assert.ok(segDist(p, spine[k - 1], spine[k]) > 0.1, `${c.name} ${j.name} frame ${f}`);
      });
    }
  }
});

test("limbs do not pass through the partner's limbs (joint-to-bone clearance >= 4.5 cm)", () => {
  const handChain = /Hand|Index|Thumb|FingerBase/;
  for (const c of scene.characters) {
    const o = partnerOf(c);
    const ob = bones(o).filter(
      ([, j]) =>
        len(o.joints[j].offset) > 0.02 && !(handChain.test(o.joints[j].name) && !/ForeArm/.test(o.joints[j].name)),
    );
    let worst = Infinity,
      where = '';
    for (let f = 0; f < scene.frameCount; f += 2) {
      const P = T.get(c)[f].p,
        Q = T.get(o)[f].p;
      c.joints.forEach((j, ji) => {
        if (handChain.test(j.name)) return; // the hands are in contact on purpose
        for (const [p, k] of ob) {
          const d = segDist(P[ji], Q[p], Q[k]);
          if (d < worst) {
            worst = d;
            where = `${j.name} near ${o.joints[k].name} bone, frame ${f}`;
          }
        }
      });
    }
    assert.ok(worst > 0.045, `${c.name}: ${worst.toFixed(3)} m, ${where}`);
  }
});

// ---- natural poses ----------------------------------------------------------------------------
/** Direction of bone j -> child in the local frame of joint j's parent bone (rows of R^T). */
function localDir(R, j, v) {
  const o = 9 * j;
  return [
    R[o] * v[0] + R[o + 3] * v[1] + R[o + 6] * v[2],
    R[o + 1] * v[0] + R[o + 4] * v[1] + R[o + 7] * v[2],
    R[o + 2] * v[0] + R[o + 5] * v[1] + R[o + 8] * v[2],
  ];
}

test('elbows and knees bend the right way, never straight-locked or folded flat', () => {
  for (const c of scene.characters) {
    for (const fr of T.get(c)) {
      for (const side of ['Left', 'Right']) {
        // Elbow: in the upper arm's frame (T-pose rest), the forearm flexes forward (+z).
        const arm = idx(c, `${side}Arm`),
          fore = idx(c, `${side}ForeArm`),
          hand = idx(c, `${side}Hand`);
        const fd = localDir(fr.R, arm, norm(sub(fr.p[hand], fr.p[fore])));
        const ud = norm(sub(fr.p[fore], fr.p[arm]));
        const elbowFlex =
          (Math.acos(Math.max(-1, Math.min(1, dot(ud, norm(sub(fr.p[hand], fr.p[fore])))))) * 180) / Math.PI;
        assert.ok(fd[2] > 0, `${c.name} ${side} elbow bends backwards`);
        assert.ok(elbowFlex > 15 && elbowFlex < 150, `${c.name} ${side} elbow flexion ${elbowFlex}`);
        // Knee: in the thigh's frame, the shin swings backwards (-z).
        const up = idx(c, `${side}UpLeg`),
          knee = idx(c, `${side}Leg`),
          ankle = idx(c, `${side}Foot`);
        const sd = localDir(fr.R, up, norm(sub(fr.p[ankle], fr.p[knee])));
        const td = norm(sub(fr.p[knee], fr.p[up]));
        const kneeFlex =
          (Math.acos(Math.max(-1, Math.min(1, dot(td, norm(sub(fr.p[ankle], fr.p[knee])))))) * 180) / Math.PI;
        assert.ok(sd[2] < 0, `${c.name} ${side} knee bends forwards`);
        assert.ok(kneeFlex > 3 && kneeFlex < 60, `${c.name} ${side} knee flexion ${kneeFlex}`);
      }
    }
  }
});

test('the partners face each other, heads included', () => {
  for (const c of scene.characters) {
    const o = partnerOf(c);
    const head = idx(c, 'Head');
    for (let f = 0; f < scene.frameCount; f++) {
      const P = T.get(c)[f].p,
        Q = T.get(o)[f].p;
      const fwd = norm(cross(sub(P[idx(c, 'LeftUpLeg')], P[idx(c, 'RightUpLeg')]), [0, 1, 0]));
      const toPartner = sub(Q[idx(o, 'Hips')], P[idx(c, 'Hips')]);
      assert.ok(dot(fwd, norm([toPartner[0], 0, toPartner[2]])) > 0.85, `${c.name} pelvis turned away at frame ${f}`);
      // the face (head's local +z) points at the partner's head
      const R = T.get(c)[f].R;
      const face = [R[9 * head + 2], R[9 * head + 5], R[9 * head + 8]];
      const toHead = norm(sub(Q[idx(o, 'Head')], P[head]));
      assert.ok(dot(face, toHead) > 0.8, `${c.name} not looking at ${o.name} at frame ${f}: ${dot(face, toHead)}`);
    }
  }
});

test('motion is smooth: no joint jumps between frames', () => {
  for (const c of scene.characters) {
    const fr = T.get(c);
    for (let f = 1; f < fr.length; f++) {
      for (let j = 0; j < c.joints.length; j++) {
        const v = len(sub(fr[f].p[j], fr[f - 1].p[j])) * scene.fps;
        assert.ok(v < 2.0, `${c.name} ${c.joints[j].name} moves ${v} m/s at frame ${f}`);
      }
    }
    // channel curves continuous too (no 360-degree Euler flips)
    for (let f = 1; f < c.frameCount; f++) {
      for (let k = 0; k < c.channelCount; k++) {
        const d = Math.abs(c.motion[f * c.channelCount + k] - c.motion[(f - 1) * c.channelCount + k]);
        assert.ok(d < 20, `${c.name} channel ${k} jumps ${d} at frame ${f}`);
      }
    }
  }
});

// ---- the script ---------------------------------------------------------------------------------
test('scripts/make-demo.mjs --synthetic writes the same bytes every run, quickly', () => {
  const dirs = [mkdtempSync(join(tmpdir(), 'duet-demo-')), mkdtempSync(join(tmpdir(), 'duet-demo-'))];
  try {
    const t0 = Date.now();
    for (const d of dirs) {
      execFileSync(process.execPath, [join(repo, 'scripts', 'make-demo.mjs'), '--synthetic', d], { stdio: 'pipe' });
    }
    assert.ok((Date.now() - t0) / 2 < 2000, 'under 2 s per run');
    const manifest = JSON.parse(readFileSync(join(dirs[0], 'scene.json'), 'utf8'));
    assert.equal(manifest.fps, 30);
    assert.deepEqual(manifest.files, ['demo-lead.bvh', 'demo-follow.bvh']);
    assert.match(manifest.name, /^Demo: /);
    for (const f of [...manifest.files, 'scene.json']) {
      assert.ok(readFileSync(join(dirs[0], f)).equals(readFileSync(join(dirs[1], f))), `${f} differs between runs`);
    }
    const back = parseBVH(readFileSync(join(dirs[0], 'demo-lead.bvh'), 'utf8'), { file: 'demo-lead.bvh' });
    assert.equal(back.frameCount, 240);
    assert.equal(readFileSync(join(dirs[0], 'demo-lead.bvh'), 'utf8'), writeBVH(lead));
  } finally {
    for (const d of dirs) rmSync(d, { recursive: true, force: true });
  }
});

test("scripts/make-demo.mjs ships the CMU pair unchanged, with CMU's acknowledgement", () => {
  const dir = mkdtempSync(join(tmpdir(), 'duet-demo-'));
  const dataDir = process.env.DUET_DATA_DIR || resolve(repo, '../shared/data/cmu');
  try {
    execFileSync(process.execPath, [join(repo, 'scripts', 'make-demo.mjs'), dir], { stdio: 'pipe' });
    const manifest = JSON.parse(readFileSync(join(dir, 'scene.json'), 'utf8'));
    assert.deepEqual(manifest.files, DEMO_PAIR.files);
    assert.deepEqual(manifest.characters, DEMO_PAIR.characters);
    for (const f of manifest.files)
      assert.ok(readFileSync(join(dir, f)).equals(readFileSync(join(dataDir, f))), `${f} as in the CMU folder`);
    const readme = readFileSync(join(dir, 'README.txt'), 'utf8');
    assert.match(readme, /obtained from mocap\.cs\.cmu\.edu/);
    assert.match(readme, /NSF EIA-0196217/);
    assert.match(
      readFileSync(join(dataDir, 'README.txt'), 'utf8'),
      new RegExp(DEMO_CREDIT.acknowledgement.slice(0, 40).replace(/\./g, '\\.')),
      "the acknowledgement is CMU's words",
    );
    execFileSync(process.execPath, [join(repo, 'scripts', 'make-demo.mjs'), dir], { stdio: 'pipe' }); // a re-run overwrites
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('scripts/make-demo.mjs without the CMU folder says where it looked and fails', () => {
  const dir = mkdtempSync(join(tmpdir(), 'duet-demo-'));
  try {
    assert.throws(
      () =>
        execFileSync(process.execPath, [join(repo, 'scripts', 'make-demo.mjs'), dir], {
          stdio: 'pipe',
          env: { ...process.env, DUET_DATA_DIR: join(dir, 'nowhere') },
        }),
      (e) => /22_17\.bvh, 23_17\.bvh not found in .*nowhere/.test(String(e.stderr)),
    );
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

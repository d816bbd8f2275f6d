// Tests for the synthetic demo scene (core/demo): hands on the partner, no joint inside the other's
// body, limb clearance, joint bends, facing each other, smooth motion.
// Run: node --test core/test/demo-contact.test.js

import { test } from 'node:test';
import assert from 'node:assert/strict';

import {
  scene,
  cross,
  dot,
  len,
  norm,
  sub,
  add,
  segDist,
  idx,
  T,
  partnerOf,
  bones,
  restHeight,
  fraction,
} from './demo-fixture.js';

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

// Tests for the synthetic demo scene (core/demo): structure, the BVH round trip, sizes, feet.
// Contacts, clearances and smoothness: demo-contact.test.js; scripts/make-demo.mjs: demo-script.test.js.
// Run: node --test core/test/demo.test.js

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { makeDemoScene } from '../demo/make-demo-scene.js';
import { parseBVH, writeBVH } from '../formats/bvh.js';
import { forwardKinematics } from '../scene/fk.js';

import { scene, lead, follow, len, sub, idx, T, bones, restHeight, fraction, CMU_PARENTS } from './demo-fixture.js';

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

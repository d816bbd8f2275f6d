// The measures on the rigs on a hand-made input: two characters of two vertices and one bone
// each, whose numbers can be worked out by hand.
import test from 'node:test';
import assert from 'node:assert/strict';
import { boneErrorPct, contactErrorMm, footSlideMm, penetrationMaxMm } from '../rig/measures.js';

// character 0: vertices 0-1 (a bone along y), character 1: vertices 2-3, 0.2 m away in x
function input(frames) {
  const V = 4,
    positions = new Float64Array(frames * V * 3);
  for (let f = 0; f < frames; f++) {
    positions.set([0, 0, 0, 0, 1, 0, 0.2, 0, 0, 0.2, 1, 0], f * V * 3);
  }
  return {
    frames,
    vertices: V,
    positions,
    vertexCharacter: Int32Array.of(0, 0, 1, 1),
    bones: [
      { a: 0, b: 1, character: 0, segment: 0, radius: 0.05, lengthScale: 1.1 },
      { a: 2, b: 3, character: 1, segment: 0, radius: 0.12, lengthScale: 1 },
    ],
  };
}

test('contact error: the mean change of inter-character distances under 0.25 m, NaN vertices skipped', () => {
  const inp = input(2);
  const moved = Float64Array.from(inp.positions);
  // frame 0: vertex 2 moves 10 mm away from vertex 0 (0.2 -> 0.21); the pairs: (0,2) and (1,3), two frames
  moved[3 * 2] += 0.01;
  const r = contactErrorMm(inp, moved);
  assert.equal(r.contactPairFrames, 4);
  assert.ok(Math.abs(r.contactErrorMm - 10 / 4) < 1e-9, `${r.contactErrorMm}`);
  moved[3 * 3] = NaN;
  assert.equal(contactErrorMm(inp, moved).contactPairFrames, 3);
});

test("bone error against lengthScale x reference x the settings' scales", () => {
  const inp = input(1);
  const [c0, c1] = boneErrorPct(inp, inp.positions);
  assert.ok(Math.abs(c0.meanPct - (0.1 / 1.1) * 100) < 1e-9); // target 1.1 m, length 1 m
  assert.equal(c1.meanPct, 0);
  const [d0] = boneErrorPct(inp, inp.positions, { scale: [1 / 1.1], segmentScale: [] });
  assert.ok(d0.meanPct < 1e-9);
  const [e0] = boneErrorPct(inp, inp.positions, { segmentScale: [{ spine: 1 / 1.1 }] });
  assert.ok(e0.meanPct < 1e-9);
});

test('foot slide: the largest horizontal drift from the phase start, vertical motion ignored', () => {
  const inp = input(3);
  const p = Float64Array.from(inp.positions);
  p[(1 * 4 + 0) * 3] += 0.003;
  p[(2 * 4 + 0) * 3 + 2] += 0.004;
  p[(2 * 4 + 0) * 3 + 1] += 0.5;
  const r = footSlideMm(inp, p, [[0, 0, 2]]);
  assert.ok(Math.abs(r.footSlideMaxMm - 4) < 1e-9 && Math.abs(r.footSlideMm - 4) < 1e-9, JSON.stringify(r));
});

test('penetration: capsules of different characters, r1 + r2 - distance', () => {
  const inp = input(1);
  const r = penetrationMaxMm(inp, inp.positions); // 0.05 + 0.12 - 0.2 < 0
  assert.equal(r.penetrationMaxMm, 0);
  const closer = Float64Array.from(inp.positions);
  closer[6] = closer[9] = 0.1; // character 1's bone 0.1 m away: overlap 0.07 m
  const s = penetrationMaxMm(inp, closer);
  assert.ok(Math.abs(s.penetrationMaxMm - 70) < 1e-9 && s.penetrationFrames === 1, JSON.stringify(s));
});

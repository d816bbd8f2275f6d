// Held-out check of the foot-plant thresholds (wasm/src/solver/foot_plants.h; issue #13): per
// CMU take at 30 fps, the detected phases (report.plants) against two plain readings of the
// input: recall of clearly standing frames (a contact vertex within 5 cm of its lowest height,
// slower than 0.05 m/s, for at least 0.2 s) and the share of phase frames where the vertex moves
// faster than 0.10 m/s. The thresholds were looked at on 18_01 and 22_12 (tuning); 18_05, 22_07
// and 22_17 are held out.  node bench/plants.mjs
import path from 'node:path';
import { cmuTakes } from '../tests/data-dir.js';
import { loadScene, runNativeEngine } from '../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../core/solver/solver-input.js';

const TUNING = ['18_01', '22_12'];
const STANDING_HEIGHT = 0.05,
  STANDING_SPEED = 0.05,
  STANDING_SECONDS = 0.2,
  MOVING_SPEED = 0.1;

console.log('| Take | Split | Standing frames inside phases | Phase frames faster than 0.10 m/s |\n|---|---|---|---|');
for (const [A, B] of cmuTakes()) {
  const take = path.basename(A, '.bvh');
  const input = buildSolverInput(await loadScene([A, B]), { fps: 30 });
  const ones = settingsText({ scale: input.characters.map(() => 1), threads: 1 });
  const { report } = await runNativeEngine(encodeSolverInput(input), ones, { quiet: true });
  const { frames: F, vertices: V, positions: P, fps } = input;
  const at = (f, v, c) => P[(f * V + v) * 3 + c];
  const speed = (f, v) => {
    const a = Math.max(0, f - 1),
      b = Math.min(F - 1, f + 1);
    let d = 0;
    for (let c = 0; c < 3; c++) d += (at(b, v, c) - at(a, v, c)) ** 2;
    return (Math.sqrt(d) * fps) / (b - a);
  };
  const phases = new Map(); // vertex -> [[first, last]]
  for (const [v, first, last] of report.plants) phases.set(v, [...(phases.get(v) ?? []), [first, last]]);
  let standing = 0,
    standingIn = 0,
    phaseFrames = 0,
    moving = 0;
  for (const [v, list] of phases) {
    let minH = Infinity;
    for (let f = 0; f < F; f++) minH = Math.min(minH, at(f, v, 1));
    const inPhase = new Uint8Array(F);
    for (const [a, b] of list) inPhase.fill(1, a, b + 1);
    const still = (f) => at(f, v, 1) - minH <= STANDING_HEIGHT && speed(f, v) <= STANDING_SPEED;
    for (let f = 0; f < F;) {
      if (!still(f)) {
        f++;
        continue;
      }
      let g = f;
      while (g < F && still(g)) g++;
      if ((g - f) / fps >= STANDING_SECONDS)
        for (let k = f; k < g; k++) {
          standing++;
          standingIn += inPhase[k];
        }
      f = g;
    }
    for (let f = 0; f < F; f++)
      if (inPhase[f]) {
        phaseFrames++;
        if (speed(f, v) > MOVING_SPEED) moving++;
      }
  }
  const split = TUNING.includes(take) ? 'tuning' : 'held out';
  console.log(
    `| ${take} | ${split} | ${(standingIn / standing).toFixed(3)} (${standingIn}/${standing}) | ` +
      `${(moving / phaseFrames).toFixed(3)} (${moving}/${phaseFrames}) |`,
  );
}

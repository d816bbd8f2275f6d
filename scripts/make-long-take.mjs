// node scripts/make-long-take.mjs [--seconds 600] [--out build/long] [--blend 60]
// A long two-person take made from the CMU pairs of subjects 22 and 23 (takes 07, 17, 12, in
// that order, round and round; ../shared/data/cmu or DUET_DATA_DIR), at the source's 120 fps,
// for the length benchmark and tests. Never committed: it is written under build/.
//
// Each take after the first is moved on the ground (both performers together, so their
// interaction is kept) to start where the motion so far ends, and the two overlap over
// `--blend` frames, cross-faded with a smoothstep weight (rotations along the shorter way
// round): the seams are continuous. Writes A.bvh and B.bvh (one per performer, CMU layout
// with its T-pose first line) named long-<seconds>s-22.bvh and long-<seconds>s-23.bvh.
import fs from 'node:fs';
import path from 'node:path';
import { parseBVH } from '../core/formats/bvh.js';
import { writeBVHStream } from '../core/formats/bvh-stream.js';
import { cmuDir, repoRoot } from '../tests/data-dir.js';

const TAKES = ['07', '17', '12'];
const SUBJECTS = ['22', '23'];

function option(name, fallback) {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
}

/** Rotation channels blend along the shorter way round; positions linearly. */
function blendValue(a, b, w, rotation) {
  if (!rotation) return a + w * (b - a);
  const d = ((((b - a) % 360) + 540) % 360) - 180;
  return a + w * d;
}

/**
 * longTake(pairs, frames, blend) -> [motionA, motionB] (Float64Array, frames x C each).
 * pairs: per take, [characterA, characterB] of one hierarchy per subject.
 */
export function longTake(pairs, frames, blend) {
  const C = pairs[0][0].channelCount;
  const joints = pairs[0][0].joints;
  const rotation = new Uint8Array(C);
  for (const j of joints) {
    j.channels.forEach((c, k) => {
      rotation[j.channelOffset + k] = c.endsWith('rotation') ? 1 : 0;
    });
  }
  const root = joints.find((j) => j.parent < 0);
  const px = root.channelOffset + root.channels.indexOf('Xposition');
  const pz = root.channelOffset + root.channels.indexOf('Zposition');
  const out = [new Float64Array(frames * C), new Float64Array(frames * C)];
  // the pair's ground centre at frame f of a motion pair
  const centre = (mA, mB, f) => [(mA[f * C + px] + mB[f * C + px]) / 2, (mA[f * C + pz] + mB[f * C + pz]) / 2];
  let written = 0;
  for (let t = 0; written < frames; t++) {
    const [a, b] = pairs[t % pairs.length];
    const overlap = written === 0 ? 0 : Math.min(blend, written, a.frameCount - 1);
    const start = written - overlap;
    // move this take so its first frame's centre is the motion's centre where the overlap starts
    const [cx, cz] = written === 0 ? [0, 0] : centre(out[0], out[1], start);
    const [ox, oz] = centre(a.motion, b.motion, 0);
    const dx = written === 0 ? 0 : cx - ox,
      dz = written === 0 ? 0 : cz - oz;
    const n = Math.min(a.frameCount, frames - start);
    [a, b].forEach((ch, p) => {
      const o = out[p];
      for (let f = 0; f < n; f++) {
        const src = f * C,
          dst = (start + f) * C;
        const s = f < overlap ? (f + 1) / (overlap + 1) : 1;
        const w = s * s * (3 - 2 * s);
        for (let c = 0; c < C; c++) {
          let v = ch.motion[src + c];
          if (c === px) v += dx;
          if (c === pz) v += dz;
          o[dst + c] = w === 1 ? v : blendValue(o[dst + c], v, w, rotation[c]);
        }
      }
    });
    written = start + n;
  }
  return out;
}

async function main() {
  const seconds = Number(option('seconds', '600'));
  const blend = Number(option('blend', '60'));
  const outDir = path.resolve(repoRoot, option('out', 'build/long'));
  if (!(seconds > 0)) throw new Error('--seconds must be a positive number');
  const pairs = TAKES.map((take) =>
    SUBJECTS.map((s) => {
      const file = path.join(cmuDir, `${s}_${take}.bvh`);
      return parseBVH(fs.readFileSync(file), { file });
    }),
  );
  const fps = Math.round(1 / pairs[0][0].frameTime);
  const frames = Math.round(seconds * fps);
  const motions = longTake(pairs, frames, blend);
  fs.mkdirSync(outDir, { recursive: true });
  for (let p = 0; p < 2; p++) {
    const base = pairs[0][p];
    const file = path.join(outDir, `long-${seconds}s-${SUBJECTS[p]}.bvh`);
    const ch = { ...base, name: `long-${seconds}s-${SUBJECTS[p]}`, motion: motions[p], frameCount: frames };
    await writeBVHStream(ch, fs.createWriteStream(file));
    console.log(
      `${path.relative(repoRoot, file)}: ${frames} frames at ${fps} fps (${seconds} s), ` +
        `${(fs.statSync(file).size / 1e6).toFixed(1)} MB`,
    );
  }
}

if (import.meta.url === `file://${process.argv[1]}`) {
  main().catch((e) => {
    console.error(`make-long-take: ${e.message}`);
    process.exit(1);
  });
}

// Where the shared motion-capture takes live: tests read them there, never from a copy.
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const repoRoot = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
export const cmuDir = process.env.DUET_DATA_DIR || path.resolve(repoRoot, '../shared/data/cmu');

/** Every .bvh file in the CMU folder, sorted. */
export function cmuFiles() {
  return fs
    .readdirSync(cmuDir)
    .filter((f) => f.toLowerCase().endsWith('.bvh'))
    .sort()
    .map((f) => path.join(cmuDir, f));
}

/** Paired two-subject takes: [[A.bvh, B.bvh], ...] grouped by take number (NN_MM.bvh). */
export function cmuTakes() {
  const byTake = new Map();
  for (const f of cmuFiles()) {
    const m = /^(\d+)_(\d+)\.bvh$/i.exec(path.basename(f));
    if (!m) continue;
    const key = m[2];
    if (!byTake.has(key)) byTake.set(key, []);
    byTake.get(key).push(f);
  }
  return [...byTake.values()].filter((fs2) => fs2.length >= 2).map((fs2) => fs2.slice(0, 2));
}

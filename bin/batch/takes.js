// What a batch is made of: takes (the clips of one interaction) and a recipe (the `duet
// retarget` options every take is solved with).
import fs from 'node:fs';
import path from 'node:path';
import { SOLVER_OPTIONS } from '../commands/solver-options.js';

const CLIP = /\.(bvh|fbx)$/i;

/**
 * Takes from folders and files: clips named <subject>_<take>.<ext> (the CMU pairs: 18_01 and
 * 19_01 are take 01) are grouped by take; any other clip is a take of its own.
 * Returns [{ take, files: [absolute paths] }] sorted by take.
 */
export function findTakes(inputs) {
  const files = [];
  for (const input of inputs) {
    const st = fs.statSync(input, { throwIfNoEntry: false });
    if (!st) throw new Error(`no such file or folder: ${input}`);
    if (st.isDirectory()) {
      for (const n of fs.readdirSync(input).sort()) if (CLIP.test(n)) files.push(path.resolve(input, n));
    } else {
      files.push(path.resolve(input));
    }
  }
  const byTake = new Map();
  for (const f of files) {
    const m = /^\d+_(\d+)\.(bvh|fbx)$/i.exec(path.basename(f));
    const take = m ? m[1] : path.basename(f).replace(CLIP, '');
    if (!byTake.has(take)) byTake.set(take, []);
    byTake.get(take).push(f);
  }
  if (byTake.size === 0) throw new Error(`no .bvh or .fbx clips in ${inputs.join(', ')}`);
  return [...byTake.entries()]
    .sort(([a], [b]) => a.localeCompare(b))
    .map(([take, fs2]) => ({ take, files: fs2.sort() }));
}

// Recipe keys that `duet retarget` takes as options (the output and report are the batch's):
// the solver's from the settings schema, and the scene's.
const OPTIONS = new Set([
  ...SOLVER_OPTIONS.map((s) => s.cli.name),
  'scale',
  'segment-scale',
  'fps',
  'start',
  'end',
  'take',
]);

/**
 * A recipe (JSON: { "scale": [1.1, 0.9], "lv0": 10, "balance": true, ... }) as `duet retarget`
 * arguments, solved on the native engine. Threads default to 1: a worker pool already keeps
 * every core busy, one take per process.
 */
export function recipeArgs(recipe) {
  const args = [];
  for (const [key, value] of Object.entries({ threads: 1, ...recipe })) {
    if (!OPTIONS.has(key)) throw new Error(`recipe: unknown setting "${key}" (known: ${[...OPTIONS].join(', ')})`);
    if (value === true) args.push(`--${key}`);
    else if (value !== false && value !== null) {
      args.push(`--${key}`, Array.isArray(value) ? value.join(',') : String(value));
    }
  }
  return [...args, '--engine', 'native', '--quiet'];
}

export function readRecipe(file) {
  let recipe;
  try {
    recipe = JSON.parse(fs.readFileSync(file, 'utf8'));
  } catch (e) {
    throw new Error(`recipe ${file}: ${e.code === 'ENOENT' ? 'no such file' : e.message}`, { cause: e });
  }
  recipeArgs(recipe); // refuses unknown settings now, not in every job
  return recipe;
}

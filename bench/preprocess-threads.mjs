// node bench/preprocess-threads.mjs [--seconds 60,600] [--rounds 2]: the preprocessing (per-frame
// interaction mesh and Laplacian, solver/preprocess.cpp) of long takes (scripts/make-long-take.mjs,
// build/long) on one worker against the module's pthread pool, WASM in this Node process and
// native (a fresh duet-native with threads 1 and N), alternating in one run so the ratio holds
// on a shared machine. The result does not depend on the count; this checks the mesh edge total
// too. Prints a markdown table (also build/bench/preprocess-threads.md).
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync, spawnSync } from 'node:child_process';
import { repoRoot } from '../tests/data-dir.js';
import { loadScene, NATIVE_ENGINE } from '../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../core/solver/solver-input.js';
import { createWasmSolver } from '../core/solver/wasm-engine.js';
import { disposeDuetModule, loadDuetModule } from '../core/solver/wasm-module.js';
import { tableRow } from './markdown.js';

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const SECONDS = arg('seconds', '60,600').split(',').map(Number);
const ROUNDS = Number(arg('rounds', '2'));
const POOL = Math.max(2, os.availableParallelism());
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-pre-'));
const lines = [];
const say = (s = '') => {
  lines.push(s);
  console.log(s);
};

function takeFiles(seconds) {
  const files = ['22', '23'].map((s) => path.join(repoRoot, 'build/long', `long-${seconds}s-${s}.bvh`));
  if (!files.every((f) => fs.existsSync(f)))
    execFileSync(process.execPath, [path.join(repoRoot, 'scripts/make-long-take.mjs'), '--seconds', String(seconds)]);
  return files;
}

/** Native preprocessing ms: a fresh duet-native solving one Lv0-only pass (the report's timing). */
function nativePreprocessMs(bytes, threads) {
  const scene = path.join(tmp, 'scene.bin'),
    st = path.join(tmp, 'settings.txt');
  fs.writeFileSync(scene, bytes);
  fs.writeFileSync(st, settingsText({ method: 'mr', lv0: 1, lv1: 0, threads }));
  const r = spawnSync(NATIVE_ENGINE, ['solve', scene, st, path.join(tmp, 'out.bin'), '--quiet'], {
    encoding: 'utf8',
    maxBuffer: 1 << 28,
  });
  if (r.status !== 0) throw new Error(`duet-native: ${r.stderr}`);
  return JSON.parse(r.stdout).timing.preprocessMs;
}

const module = await loadDuetModule({ poolSize: POOL });
try {
  say(`# Preprocessing on the pool\n\n${new Date().toISOString().slice(0, 16)}Z, ${os.availableParallelism()} cores,`);
  say(`load average ${os.loadavg()[0].toFixed(1)} at the start; best of ${ROUNDS} alternating rounds, ms.\n`);
  say(`| Take | Frames | WASM 1 | WASM ${POOL} | speed-up | native 1 | native ${POOL} | speed-up | same edges |`);
  say('|---|---|---|---|---|---|---|---|---|');
  for (const seconds of SECONDS) {
    const input = buildSolverInput(await loadScene(takeFiles(seconds)), { fps: 30 });
    const bytes = encodeSolverInput(input);
    const best = { w1: Infinity, wN: Infinity, n1: Infinity, nN: Infinity };
    const edges = new Set();
    for (let r = 0; r < ROUNDS; r++) {
      for (const [key, threads] of [
        ['w1', 1],
        ['wN', POOL],
      ]) {
        const solver = createWasmSolver(module, bytes, { threads });
        best[key] = Math.min(best[key], solver.preprocessMs);
        // the mesh of a few frames, to check the result does not depend on the count
        let total = 0;
        for (let f = 0; f < input.frames; f += 997) total += solver.meshEdges(f).length;
        edges.add(total);
        solver.dispose();
      }
      best.n1 = Math.min(best.n1, nativePreprocessMs(bytes, 1));
      best.nN = Math.min(best.nN, nativePreprocessMs(bytes, POOL));
    }
    const x = (a, b) => (a / b).toFixed(2);
    const wasm = [best.w1.toFixed(0), best.wN.toFixed(0), x(best.w1, best.wN)];
    const native = [best.n1.toFixed(0), best.nN.toFixed(0), x(best.n1, best.nN)];
    say(tableRow([`${seconds} s`, input.frames, ...wasm, ...native, edges.size === 1 ? 'yes' : 'no']));
  }
} finally {
  disposeDuetModule(module);
  fs.rmSync(tmp, { recursive: true, force: true });
}
fs.mkdirSync(path.join(repoRoot, 'build/bench'), { recursive: true });
fs.writeFileSync(path.join(repoRoot, 'build/bench/preprocess-threads.md'), lines.join('\n') + '\n');

// npm run bench:wasm: the WebAssembly engine against the native one, and in Chromium.
//  1. WASM/native time for MR (10,5), one thread, on every CMU take at 30 fps: the first solve
//     of a scene (cold) and a re-solve after a scale change (warm: factorisations reused).
//     1b. per stage (preprocessing: mesh and Laplacians; Lv0; Lv1), cold in a fresh process of
//     each engine (WASM: bench/cold-stages.js in Node and in a fresh Chromium's worker, what a
//     user's first solve pays), the first solve of the take in a Node process that solved the demo
//     first (what a user's own first take pays in the editor, which opens on the demo), and warm.
//     `node bench/wasm.mjs --stages` prints only this table (build/bench/wasm-stages.md);
//     `--baseline=DIR` adds another build's rows (DIR/wasm: its public/wasm, DIR/duet-native), runs alternated.
//     1c. `--visits` (only this table, build/bench/wasm-visits.md): a returning visitor in Chromium,
//     three visits in one profile (the WASM file revalidated as the server serves it), each visit's
//     first solve and the size of Chromium's wasm code cache after it; then the same with V8's caching
//     delay off (what a returning visitor gets once V8 has written the cache, after a long session).
//  2. Lv1 speed-up from 1 to 2 threads (native and WASM), on a 20 s ping-pong of the longest take.
//  3. Cost against clip length (5, 10, 20, 40 s ping-pong), native, one thread.
//  4. In headless Chromium, a 10 s clip: after a scale change, when Lv0 is done, when the first
//     window arrives, when the whole MR (10,5) is done; the real-time factor.
//  5. Memory: a 60 s two-character clip in the module's fixed memory (DUET_WASM_MEMORY, 1 GiB).
// Prints a markdown report (also build/bench/wasm.md) with the paper's figures beside ours.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { cmuTakes, repoRoot } from '../tests/data-dir.js';
import { loadScene, NATIVE_ENGINE, runNativeEngine } from '../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../core/solver/solver-input.js';
import { createWasmSolver } from '../core/solver/wasm-engine.js';
import { disposeDuetModule, loadDuetModule } from '../core/solver/wasm-module.js';
import { pingPongInput } from './long-input.js';
import { browserTiming } from './browser-timing.js';
import { chromiumStages, chromiumVisits } from './wasm-cold-browser.js';
import { tableHeader, tableRow } from './markdown.js';
import { DEMO_PAIR } from '../core/demo/demo-defaults.js';

const outDir = path.join(repoRoot, 'build/bench');
fs.mkdirSync(outDir, { recursive: true });
const MR = { method: 'mr', lv0: 10, lv1: 5 };
const f1 = (v) => (v === null || v === undefined ? '-' : v.toFixed(1));
const lines = [];
const say = (s = '') => {
  lines.push(s);
  console.log(s);
};

// cold: the first solve of a freshly preprocessed scene; warm: a re-solve with the
// factorisations reused. Each is the fastest of three, as this machine is shared and noisy.
const COLD_RUNS = 3;
const fastest = (timings) => timings.sort((a, b) => a.totalMs - b.totalMs)[0];

async function nativeTimes(bytes, settings) {
  const colds = [];
  for (let i = 0; i < COLD_RUNS; i++)
    colds.push((await runNativeEngine(bytes, settingsText(settings), { quiet: true, repeat: 1 })).report.timing);
  const warm = (await runNativeEngine(bytes, settingsText(settings), { quiet: true, repeat: 4 })).report.timing;
  return { cold: fastest(colds), warm };
}

function wasmTimes(module, bytes, settings) {
  const text = settingsText(settings);
  const colds = [];
  let warm = null,
    preprocessMs = 0;
  for (let i = 0; i < COLD_RUNS; i++) {
    const solver = createWasmSolver(module, bytes, { threads: settings.threads });
    try {
      colds.push(solver.run(text).report.timing);
      preprocessMs = solver.preprocessMs;
      if (i === COLD_RUNS - 1) warm = fastest([1, 2, 3].map(() => solver.run(text).report.timing));
    } finally {
      solver.dispose();
    }
  }
  return { cold: fastest(colds), warm, preprocessMs };
}

const STAGES = [
  ['preprocessing', 'preprocessMs'],
  ['Lv0', 'lv0Ms'],
  ['Lv1', 'lv1Ms'],
  ['solve (Lv0, Lv1 and the rest)', 'totalMs'],
];

/**
 * One fresh Node process on the WASM module in wasmDir (null: public/wasm), bench/wasm-cold.mjs:
 * its first solve (cold) and, after it, re-solves of the same scene preprocessed again (warm).
 */
function wasmProcessTimes(dir, wasmDir, { afterDemo = false } = {}) {
  const env = wasmDir ? { ...process.env, DUET_WASM_DIR: wasmDir } : process.env;
  const args = ['scene.bin', 'settings.txt'].map((f) => path.join(dir, f));
  if (afterDemo) args.push(`--after=${path.join(dir, 'demo.bin')}`);
  const script = path.join(repoRoot, 'bench/wasm-cold.mjs');
  const out = execFileSync(process.execPath, [script, ...args, '1'], { encoding: 'utf8', env });
  return JSON.parse(out.trim().split('\n').at(-1));
}

/**
 * Per stage, for each build (after: this tree's; before: --baseline=DIR, a copy of another
 * build's public/wasm in DIR/wasm and its duet-native in DIR/duet-native), runs alternated so
 * that both see the same load: COLD_RUNS rounds of [native cold, WASM fresh process] per build.
 */
async function stageTimes(bytes, settings, builds, demoBytes) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-wasm-cold-'));
  const text = settingsText(settings);
  try {
    fs.writeFileSync(path.join(dir, 'scene.bin'), bytes);
    fs.writeFileSync(path.join(dir, 'settings.txt'), text);
    fs.writeFileSync(path.join(dir, 'demo.bin'), demoBytes);
    const runs = builds.map(() => ({ native: [], wasm: [], afterDemo: [], chromium: [], nativeWarm: null }));
    for (let i = 0; i < COLD_RUNS; i++) {
      for (const [b, build] of builds.entries()) {
        const engine = build.native;
        runs[b].native.push((await runNativeEngine(bytes, text, { quiet: true, engine })).report.timing);
        runs[b].wasm.push(wasmProcessTimes(dir, build.wasm));
        runs[b].afterDemo.push(wasmProcessTimes(dir, build.wasm, { afterDemo: true }));
        runs[b].chromium.push(await chromiumStages(bytes, text, { wasmDir: build.wasm ?? undefined }));
      }
    }
    for (const [b, build] of builds.entries()) {
      const engine = build.native;
      runs[b].nativeWarm = (await runNativeEngine(bytes, text, { quiet: true, repeat: 4, engine })).report.timing;
    }
    // warm: the fastest re-solve, and the fastest preprocessing apart from it
    const warmOf = (list) => ({
      ...fastest(list.map((w) => w.warm)),
      preprocessMs: Math.min(...list.map((w) => w.warm.preprocessMs)),
    });
    return runs.map((r) => {
      const nativeCold = fastest(r.native);
      // native preprocessing runs once per process: its warm figure is its cold one
      const nativeWarm = { ...r.nativeWarm, preprocessMs: nativeCold.preprocessMs };
      const wasm = { cold: fastest(r.wasm), warm: warmOf(r.wasm) };
      const chromium = { cold: fastest(r.chromium), warm: warmOf(r.chromium) };
      return { nativeCold, nativeWarm, wasm, afterDemo: fastest(r.afterDemo), chromium };
    });
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
}

/** Section 1b: each stage cold (fresh processes) and warm, WASM against native, per build. */
async function stagesTable() {
  const baseline = process.argv.find((a) => a.startsWith('--baseline='))?.slice('--baseline='.length);
  const builds = [{ name: 'after', wasm: null, native: NATIVE_ENGINE }];
  if (baseline) {
    const dir = path.resolve(baseline);
    builds.unshift({ name: 'before', wasm: path.join(dir, 'wasm'), native: path.join(dir, 'duet-native') });
  }
  say('\n## 1b. Per stage, WASM / native, MR (10,5), one thread: cold = a fresh process, warm = a re-solve\n');
  say(
    "Each cold figure is the fastest of three fresh processes: Node (bench/wasm-cold.mjs, the CLI's engine) and " +
      'a freshly launched Chromium (a module worker, bench/wasm-cold-browser.js: what a first visit pays); warm = ' +
      'in the same processes, the scene preprocessed three more times (the fastest) and re-solved (the fastest of ' +
      'three), native `--repeat 4`; ratios = WASM / native. "After the demo": the take\'s first solve in a fresh ' +
      "Node process whose module has solved the demo pair first (the editor opens on it): what a user's own first " +
      'take pays.' +
      (baseline ? ` Builds: before = ${baseline}, after = this tree, runs alternated.\n` : '\n'),
  );
  const head = ['Take', 'Stage', 'native cold', 'Node cold', 'ratio', 'Node after the demo', 'ratio'];
  head.push('Chromium cold', 'ratio');
  head.push('native warm', 'Node warm', 'ratio', 'Chromium warm', 'ratio');
  const load = () => os.loadavg()[0].toFixed(1);
  const loadAtStart = load();
  say(tableHeader(baseline ? [head[0], 'Build', ...head.slice(1)] : head));
  const demoFiles = DEMO_PAIR.files.map((f) => path.join(repoRoot, 'public', 'demo', f));
  const demoBytes = encodeSolverInput(buildSolverInput(await loadScene(demoFiles), { fps: 30 }));
  for (const [A, B] of cmuTakes()) {
    const take = `${path.basename(A, '.bvh')}+${path.basename(B, '.bvh')}`;
    const bytes = encodeSolverInput(buildSolverInput(await loadScene([A, B]), { fps: 30 }));
    const times = await stageTimes(bytes, { ...MR, scale: [1.1, 0.9], threads: 1 }, builds, demoBytes);
    for (const [stage, key] of STAGES) {
      for (const [b, { nativeCold, nativeWarm, wasm, afterDemo, chromium }] of times.entries()) {
        const pair = (a, n) => [f1(a[key]), (a[key] / n[key]).toFixed(2)];
        const cold = [f1(nativeCold[key]), ...pair(wasm.cold, nativeCold), ...pair(afterDemo, nativeCold)];
        cold.push(...pair(chromium.cold, nativeCold));
        const warm = [f1(nativeWarm[key]), ...pair(wasm.warm, nativeWarm), ...pair(chromium.warm, nativeWarm)];
        say(tableRow([take, ...(baseline ? [builds[b].name] : []), stage, ...cold, ...warm]));
      }
    }
  }
  say(`\nLoad average (1 min): ${loadAtStart} at the start, ${load()} at the end.`);
}

/** Section 1c: a returning visitor's first solve per visit, and what Chromium's code cache holds. */
async function visitsTable() {
  say('\n## 1c. Returning visits in Chromium, MR (10,5), one thread: first solve per visit\n');
  say(
    'Three visits in one Chromium profile (a new browser each), duet.wasm revalidated (no-cache, ETag) as the ' +
      "server serves it; each visit's first preprocessing and solve (ms), and Chromium's wasm code cache after it.\n",
  );
  say(
    "V8 writes the cache only once 1 MB of optimised code has been compiled, or long after a quiet 2 s (its delay's " +
      're-check comes in seconds, not milliseconds: BENCHMARKS.md, "Why Chromium does not cache duet.wasm"), so ' +
      "with the defaults these short visits are all first visits; `delay off` runs Chromium with V8's caching " +
      'delay off (`--js-flags=--wasm-caching-timeout-ms=0`): the cache a long session leaves, at once.\n',
  );
  say(tableHeader(['Take', 'V8 flags', 'Visit', 'load', 'preprocessing', 'Lv0', 'Lv1', 'solve', 'code cache KB']));
  const series = [
    ['defaults', []],
    ['delay off', ['--js-flags=--wasm-caching-timeout-ms=0']],
  ];
  for (const [A, B] of cmuTakes()) {
    const take = `${path.basename(A, '.bvh')}+${path.basename(B, '.bvh')}`;
    const bytes = encodeSolverInput(buildSolverInput(await loadScene([A, B]), { fps: 30 }));
    const settings = settingsText({ ...MR, scale: [1.1, 0.9], threads: 1 });
    for (const [flags, args] of series) {
      const visits = await chromiumVisits(bytes, settings, { args });
      for (const [v, t] of visits.entries()) {
        const times = [t.loadMs, t.preprocessMs, t.lv0Ms, t.lv1Ms, t.totalMs].map(f1);
        say(tableRow([take, flags, v + 1, ...times, Math.round(t.codeCacheKB)]));
      }
    }
  }
}

const STAGES_ONLY = process.argv.includes('--stages'); // only section 1b
const VISITS_ONLY = process.argv.includes('--visits'); // only section 1c
const module = await loadDuetModule({ poolSize: Math.max(2, os.availableParallelism()) });
try {
  say(
    `# Duet: WebAssembly engine benchmark\n\n${new Date().toISOString().slice(0, 10)}, ${os.cpus()[0]?.model ?? ''}, ` +
      `${os.availableParallelism()} cores, Node ${process.version}. Times in ms, each the fastest of three: ` +
      'cold = first solve of a freshly preprocessed scene, warm = a re-solve with the factorisations reused.\n',
  );
  if (STAGES_ONLY) await stagesTable();
  else if (VISITS_ONLY) await visitsTable();
  else await allSections();
} finally {
  disposeDuetModule(module);
}
const report = STAGES_ONLY ? 'wasm-stages.md' : VISITS_ONLY ? 'wasm-visits.md' : 'wasm.md';
fs.writeFileSync(path.join(outDir, report), lines.join('\n') + '\n');

async function allSections() {
  say('## 1. WASM / native, MR (10,5), one thread\n');
  say('| Take | Frames | native cold | WASM cold | ratio cold | native warm | WASM warm | ratio warm |');
  say('|---|---|---|---|---|---|---|---|');
  let longest = null;
  {
    // warm-up: the first solve in a process pays for JIT compilation and the worker pool
    const [A, B] = cmuTakes()[0];
    const bytes = encodeSolverInput(buildSolverInput(await loadScene([A, B]), { fps: 30 }));
    wasmTimes(module, bytes, { ...MR, scale: [1.1, 0.9], threads: 1 });
    await nativeTimes(bytes, { ...MR, scale: [1.1, 0.9], threads: 1 });
  }
  for (const [A, B] of cmuTakes()) {
    const take = `${path.basename(A, '.bvh')}+${path.basename(B, '.bvh')}`;
    const input = buildSolverInput(await loadScene([A, B]), { fps: 30 });
    if (!longest || input.frames > longest.frames) longest = input;
    const bytes = encodeSolverInput(input);
    const st = { ...MR, scale: [1.1, 0.9], threads: 1 };
    const n = await nativeTimes(bytes, st);
    const w = wasmTimes(module, bytes, st);
    const pair = (run) => [f1(n[run].totalMs), f1(w[run].totalMs), (w[run].totalMs / n[run].totalMs).toFixed(2)];
    say(tableRow([take, input.frames, ...pair('cold'), ...pair('warm')]));
  }

  await stagesTable();

  say('\n## 2. Lv1 speed-up from 1 to 2 threads (20 s ping-pong of the longest take, warm)\n');
  const long20 = pingPongInput(longest, 600);
  const bytes20 = encodeSolverInput(long20);
  const n1 = (await nativeTimes(bytes20, { ...MR, scale: [1.1, 0.9], threads: 1 })).warm;
  const n2 = (await nativeTimes(bytes20, { ...MR, scale: [1.1, 0.9], threads: 2 })).warm;
  const w1 = wasmTimes(module, bytes20, { ...MR, scale: [1.1, 0.9], threads: 1 }).warm;
  const w2 = wasmTimes(module, bytes20, { ...MR, scale: [1.1, 0.9], threads: 2 }).warm;
  say('| Engine | Lv1 1 thread | Lv1 2 threads | speed-up |\n|---|---|---|---|');
  say(`| native | ${f1(n1.lv1Ms)} | ${f1(n2.lv1Ms)} | ${(n1.lv1Ms / n2.lv1Ms).toFixed(2)} |`);
  say(`| WASM | ${f1(w1.lv1Ms)} | ${f1(w2.lv1Ms)} | ${(w1.lv1Ms / w2.lv1Ms).toFixed(2)} |`);

  say('\n## 3. Cost against clip length, native, one thread, MR (10,5)\n');
  say(
    tableHeader([
      'Clip (s)',
      'Frames',
      'preprocess',
      'Lv0',
      'Lv1',
      'total cold',
      'total warm',
      'Lv1 ms/frame/iteration',
    ]),
  );
  for (const seconds of [5, 10, 20, 40]) {
    const inp = pingPongInput(longest, seconds * 30);
    const t = await nativeTimes(encodeSolverInput(inp), { ...MR, scale: [1.1, 0.9], threads: 1 });
    const cold = [f1(t.cold.preprocessMs), f1(t.cold.lv0Ms), f1(t.cold.lv1Ms), f1(t.cold.totalMs)];
    say(tableRow([seconds, inp.frames, ...cold, f1(t.warm.totalMs), (t.warm.lv1Ms / (inp.frames * 5)).toFixed(3)]));
  }

  say('\n## 4. In headless Chromium, 10 s clip (ping-pong of the longest take), after a scale change\n');
  const b = await browserTiming(pingPongInput(longest, 300), { ...MR });
  say('| | ours | the paper (GPU, 4 CPU threads) |\n|---|---|---|');
  say(`| Lv0 done | ${f1(b.lv0Ms)} ms | 690 ms |`);
  say(`| first solved window | ${f1(b.firstWindowMs)} ms | - |`);
  say(`| whole MR (10,5) | ${f1(b.doneMs)} ms | 3470 ms |`);
  say(`| Lv1 per frame per iteration | ${(b.lv1Ms / (300 * 5)).toFixed(3)} ms | 6.12 ms |`);
  say(`| real-time factor (clip s solved per wall s) | ${(10 / (b.doneMs / 1000)).toFixed(1)} | - |`);
  const ahead =
    `${b.aheadOfPlayback ? 'yes' : 'no'} ` +
    '(every window solved before playback reaches it, starting when Lv0 is done)';
  say(tableRow(['keeps ahead of 30 fps playback from the first frame', ahead, '-']));
  say(`| threads | ${b.threads} | - |`);

  say("\n## 5. Memory: 60 s clip in the module's fixed memory\n");
  const long60 = pingPongInput(longest, 1800);
  const heapBefore = module.HEAPU8.length;
  try {
    const solver = createWasmSolver(module, encodeSolverInput(long60));
    const r = solver.run(settingsText({ ...MR, scale: [1.1, 0.9], threads: 2 }));
    solver.dispose();
    const heap = `${(heapBefore / 1048576).toFixed(0)} MiB`;
    say(`60 s (1800 frames): solved in ${f1(r.report.timing.totalMs)} ms within the ${heap} heap.`);
  } catch (e) {
    say(`60 s (1800 frames): ${e.message}`);
  }
}

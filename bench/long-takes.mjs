// npm run bench:long: the cost of a take against its length, 10 s, 1 min and 10 min, made by
// scripts/make-long-take.mjs from the CMU 22/23 pairs (120 fps source, solved at 30 fps,
// MR (10,5), scale 1.1/0.9, playhead in the middle). Prints, and writes build/bench/long-takes.md
// and long-takes.svg (ms per frame against length):
//  - native (the CLI's engine, a fresh duet-native process): load (parse + solver input), solve
//    stages, ms per frame (preprocessing included) and its ratio to 10 s, peak RSS, export
//    (rotations fitted, BVH streamed to a file);
//  - Chromium (the editor's solver worker): setScene (preprocessing), a first solve (cold), then
//    a scale change: first draft, final preview and solved window at the playhead, the whole take,
//    ms per frame and its ratio to 10 s, peak resident memory of the browser's processes;
//  - the editor (build/web on the real server): opening both files through "Open clips", the time
//    until the take is on the timeline, the solve, Export BVH and Export glTF, and the main thread's
//    long tasks in each (long-editor.js).
// Options: --seconds 10,60,600; --no-browser; --no-native; --no-editor (Chromium's solver worker
// only); --editor-only (the editor alone);
// --baseline DIR (the editor of another build folder too, in the same run: both through vite
// preview, the baseline first); --profile (the editor's main thread profiled: the functions in its
// busy stretches over 200 ms; build with --minify false for names); --out NAME (long-takes).
// DUET_NATIVE_ENGINE and DUET_WASM_DIR run another build (a before/after pair).
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync, spawnSync } from 'node:child_process';
import { repoRoot } from '../tests/data-dir.js';
import { loadScene, NATIVE_ENGINE } from '../bin/commands/retarget.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../core/solver/solver-input.js';
import { retargetedCharacters } from '../core/solver/export-motion.js';
import { writeBVHStream } from '../core/formats/bvh-stream.js';
import { longBrowserTiming } from './long-browser.js';
import { editorOpenTiming, editorTiming } from './long-editor.js';
import { preview } from './preview-server.js';
import { lengthPlotSvg } from './length-svg.js';
import { tableHeader, tableRow } from './markdown.js';

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const SECONDS = arg('seconds', '10,60,600').split(',').map(Number);
const EDITOR_ONLY = process.argv.includes('--editor-only');
const BROWSER = !process.argv.includes('--no-browser'),
  NATIVE = !process.argv.includes('--no-native') && !EDITOR_ONLY,
  WORKER = BROWSER && !EDITOR_ONLY,
  EDITOR = BROWSER && !process.argv.includes('--no-editor');
const BASELINE = arg('baseline', null);
const PROFILE = process.argv.includes('--profile');
const outDir = path.join(repoRoot, 'build/bench');
const OUT = arg('out', 'long-takes');
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-long-'));
fs.mkdirSync(outDir, { recursive: true });
const MR = { method: 'mr', lv0: 10, lv1: 5 };
const SCALE = [1.1, 0.9];
// Chromium re-solves a take this short (at most about half a second) SHORT_RESCALES times and
// reports the median: one run of a 10 s re-solve (60-125 ms) moved by 2x with the host's load
const SHORT_SECONDS = 60,
  SHORT_RESCALES = 5;
const lines = [];
const say = (s = '') => {
  lines.push(s);
  console.log(s);
};
const f1 = (v) => (v === null || v === undefined ? '-' : v.toFixed(1));
const f3 = (v) => (v === null || v === undefined ? '-' : v.toFixed(3));

function takeFiles(seconds) {
  const files = ['22', '23'].map((s) => path.join(repoRoot, 'build/long', `long-${seconds}s-${s}.bvh`));
  if (!files.every((f) => fs.existsSync(f))) {
    execFileSync(process.execPath, [path.join(repoRoot, 'scripts/make-long-take.mjs'), '--seconds', String(seconds)], {
      stdio: 'inherit',
    });
  }
  return files;
}

/** A fresh duet-native process under /usr/bin/time: its report and peak RSS (MiB). */
function nativeSolve(bytes, settings) {
  const scene = path.join(tmp, 'scene.bin'),
    st = path.join(tmp, 'settings.txt'),
    pos = path.join(tmp, 'positions.bin');
  fs.writeFileSync(scene, bytes);
  fs.writeFileSync(st, settings);
  const r = spawnSync('/usr/bin/time', ['-f', 'maxrss %M', NATIVE_ENGINE, 'solve', scene, st, pos, '--quiet'], {
    encoding: 'utf8',
    maxBuffer: 1 << 28,
  });
  if (r.status !== 0) throw new Error(`duet-native: ${r.stderr}`);
  const rss = Number(/maxrss (\d+)/.exec(r.stderr)[1]) / 1024;
  const b = fs.readFileSync(pos);
  return {
    report: JSON.parse(r.stdout),
    rssMiB: rss,
    positions: new Float64Array(b.buffer, b.byteOffset, b.length / 8),
  };
}

const rows = [];
say(
  `# Duet: long takes\n\n${new Date().toISOString().slice(0, 16)}Z, ${os.cpus()[0]?.model ?? ''}, ` +
    `${os.availableParallelism()} cores, load average ${os.loadavg()[0].toFixed(1)} at the start, ` +
    `Node ${process.version}. Takes made by scripts/make-long-take.mjs ` +
    '(CMU 22/23 takes 07, 17, 12 concatenated with blended seams, 120 fps), solved at 30 fps, MR (10,5), ' +
    `scale 1.1/0.9, ${os.availableParallelism()} threads, playhead in the middle. ` +
    'One run per length (a 10-minute take is long to repeat on a shared machine).\n',
);
for (const seconds of SECONDS) {
  const files = takeFiles(seconds);
  const tl = performance.now();
  const scene = await loadScene(files);
  const input = buildSolverInput(scene, { fps: 30 });
  const loadMs = performance.now() - tl;
  const bytes = encodeSolverInput(input);
  const playhead = Math.floor(input.frames / 2);
  const settings = { ...MR, scale: SCALE, threads: os.availableParallelism(), playhead };
  const row = {
    seconds,
    frames: input.frames,
    loadMs,
    megabytes: files.reduce((n, f) => n + fs.statSync(f).size / 1e6, 0),
  };
  if (NATIVE)
    try {
      const n = nativeSolve(bytes, settingsText(settings));
      const t = n.report.timing;
      const te = performance.now();
      const { characters } = retargetedCharacters(scene, input, n.positions, { scale: SCALE });
      for (const ch of characters) await writeBVHStream(ch, fs.createWriteStream(path.join(tmp, `${ch.name}.bvh`)));
      row.native = {
        ...t,
        rssMiB: n.rssMiB,
        exportMs: performance.now() - te,
        msPerFrame: (t.preprocessMs + t.totalMs) / input.frames,
      };
      console.log(`native ${seconds} s: ${JSON.stringify(row.native)}`);
    } catch (e) {
      row.nativeError = e.message;
      console.log(`native ${seconds} s: ${e.message}`);
    }
  if (WORKER)
    try {
      const b = await longBrowserTiming(input, MR, playhead, seconds <= SHORT_SECONDS ? SHORT_RESCALES : 1);
      row.browser = {
        ...b,
        msPerFrameCold: (b.setSceneMs + b.cold.doneMs) / input.frames,
        msPerFrameWarm: b.warm.doneMs / input.frames,
      };
      delete row.browser.cold.report;
      delete row.browser.warm.report;
      console.log(`chromium ${seconds} s: ${JSON.stringify(row.browser)}`);
    } catch (e) {
      row.browserError = e.message;
      console.log(`chromium ${seconds} s: ${e.message}`);
    }
  // the timeline runs on solver frames
  const builds = BASELINE
    ? [
        ['baseline', BASELINE],
        ['current', 'build/web'],
      ]
    : [['current', null]];
  for (const [name, dir] of EDITOR ? builds : [])
    try {
      const options = { profile: PROFILE };
      let e;
      if (dir) {
        const server = await preview(dir);
        try {
          e = await editorTiming(server.url, files, input.frames, options);
        } finally {
          await server.stop();
        }
      } else e = await editorOpenTiming(files, input.frames, options);
      (row.editors ??= []).push({ name, ...e });
      console.log(`editor ${name} ${seconds} s: ${JSON.stringify({ ...e, stretches: undefined })}`);
      for (const st of e.stretches ?? []) {
        const fns = st.top.map((x) => `${x.fn} ${x.ms}`).join(' < ');
        console.log(`  ${st.ms.toFixed(0)} ms at ${(st.atMs / 1000).toFixed(1)} s: ${fns}`);
      }
    } catch (err) {
      (row.editors ??= []).push({ name, error: err.message });
      console.log(`editor ${name} ${seconds} s: ${err.message}`);
    }
  rows.push(row);
}

const base = rows[0];
if (NATIVE) say('## Native (duet-native, a fresh process)\n');
if (NATIVE)
  say(
    tableHeader([
      'Take',
      'Frames',
      'BVH MB',
      'load ms',
      'preprocess ms',
      'Lv0 chunks',
      'total solve ms',
      'ms/frame',
      'ratio to 10 s',
      'peak RSS MiB',
      'export ms',
    ]),
  );
for (const r of rows.filter((x) => x.native || x.nativeError)) {
  const n = r.native;
  if (!n) {
    say(`| ${r.seconds} s | ${r.frames} | ${f1(r.megabytes)} | ${f1(r.loadMs)} | ${r.nativeError} |`);
    continue;
  }
  const ratio = (base.native ? n.msPerFrame / base.native.msPerFrame : NaN).toFixed(2);
  say(
    tableRow([
      ...[`${r.seconds} s`, r.frames, f1(r.megabytes), f1(r.loadMs), f1(n.preprocessMs), n.lv0Chunks ?? 1],
      ...[f1(n.preprocessMs + n.totalMs), f3(n.msPerFrame), ratio, f1(n.rssMiB), f1(n.exportMs)],
    ]),
  );
}
if (rows.some((x) => x.browser)) {
  say('\n## Chromium (the solver worker, WASM)\n');
  say(
    `After a scale change: takes up to ${SHORT_SECONDS} s re-solved ${SHORT_RESCALES} times (1.1/0.9 and ` +
      '1.05/0.95 in turn), the run with the median whole-take time; longer takes once.\n',
  );
  say(
    tableHeader([
      'Take',
      'setScene ms',
      'first solve ms',
      'ms/frame cold',
      'ratio',
      'after a scale change: draft at playhead ms',
      'final preview at playhead ms',
      'solved window at playhead ms',
      'whole take ms',
      'ms/frame',
      'ratio',
      'total (setScene + first solve) s',
      'peak MiB (PSS)',
      'idle page MiB',
    ]),
  );
  for (const r of rows.filter((x) => x.browser || x.browserError)) {
    const b = r.browser;
    if (!b) {
      say(`| ${r.seconds} s | ${r.browserError} |`);
      continue;
    }
    const ratio = (key) => (base.browser ? b[key] / base.browser[key] : NaN).toFixed(2);
    const cold = [f1(b.setSceneMs), f1(b.cold.doneMs), f3(b.msPerFrameCold), ratio('msPerFrameCold')];
    const warm = [
      f1(b.warm.draftMs),
      f1(b.warm.previewMs),
      f1(b.warm.windowMs),
      f1(b.warm.doneMs),
      f3(b.msPerFrameWarm),
      ratio('msPerFrameWarm'),
    ];
    const total = ((b.setSceneMs + b.cold.doneMs) / 1000).toFixed(2);
    say(tableRow([`${r.seconds} s`, ...cold, ...warm, total, f1(b.peakMiB), f1(b.idleMiB)]));
  }
}
if (rows.some((x) => x.editors)) {
  say('\n## The editor (the built page; main-thread long tasks, over 50 ms, per phase)\n');
  say(
    'open: the files given -> the take on the timeline (+2 s); solve: until done; BVH / glTF: the click -> ' +
      "the downloads. Per phase: its time, the longest task, the long tasks' total, their count.\n",
  );
  const PHASES = [
    ['open', 'openMs'],
    ['solve', 'solveMs'],
    ['bvh', 'bvhMs'],
    ['gltf', 'gltfMs'],
  ];
  say(tableHeader(['Take', 'build', ...PHASES.map(([p]) => `${p}: ms / longest / total / count`)]));
  for (const r of rows.filter((x) => x.editors))
    for (const e of r.editors) {
      if (e.error) {
        say(`| ${r.seconds} s | ${e.name} | ${e.error} |`);
        continue;
      }
      const cell = ([p, key]) => {
        const t = e.phases[p];
        return t ? `${e[key]} / ${f1(t.longestTaskMs)} / ${f1(t.longTasksMs)} / ${t.count}` : '-';
      };
      say(tableRow([`${r.seconds} s`, e.name, ...PHASES.map(cell)]));
    }
}
const series = [];
const curve = (pick) => rows.filter((r) => pick(r) !== undefined).map((r) => [r.seconds, pick(r)]);
series.push({ name: 'native, cold (preprocessing included)', points: curve((r) => r.native?.msPerFrame) });
series.push({ name: 'Chromium, cold (setScene + first solve)', points: curve((r) => r.browser?.msPerFrameCold) });
series.push({ name: 'Chromium, after a scale change', points: curve((r) => r.browser?.msPerFrameWarm) });
fs.writeFileSync(path.join(outDir, `${OUT}.svg`), lengthPlotSvg(series));
fs.writeFileSync(path.join(outDir, `${OUT}.md`), lines.join('\n') + '\n');
fs.writeFileSync(path.join(outDir, `${OUT}.json`), JSON.stringify(rows, null, 1));
fs.rmSync(tmp, { recursive: true, force: true });

// duet retarget: read clips, solve with the chosen engine, write one BVH per character and a
// JSON report. Progress to stderr; errors are one line and a non-zero exit (bin/duet.js).
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawn } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { writeBVH } from '../../core/formats/bvh.js';
import { makeScene, uniqueCharacterNames } from '../../core/scene/scene.js';
import { buildSolverInput, encodeSolverInput, settingsText } from '../../core/solver/solver-input.js';
import { SEGMENTS } from '../../core/solver/body-model.js';
import { retargetedCharacters } from '../../core/solver/export-motion.js';
import { numberOption, parseArgs } from './parse-args.js';
import { readClipArg } from './inputs.js';
import { solverOptionHelp, solverOptionSpec, solverOptionValues, weightOptions } from './solver-options.js';
import { prepareOutputs } from './outputs.js';
import { UsageError } from './errors.js';
import { createWasmSolver } from '../../core/solver/wasm-engine.js';
import { disposeDuetModule, loadDuetModule } from '../../core/solver/wasm-module.js';
import { characterIndex, parseTargets, rigOutputs } from './rig-targets.js';
import { parseProps } from './props.js';
import { parsePins } from './pins.js';
import { pinDistanceError } from '../../core/solver/pins.js';
import { exportedProps, propFiles } from '../../core/solver/export-props.js';
import { exportTimes } from '../../core/solver/export-frames.js';
import { solveSettings } from '../../core/rig/solve-defaults.js';

const repoRoot = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
// DUET_NATIVE_ENGINE: another build of the engine (benchmarks of a before/after pair)
export const NATIVE_ENGINE = process.env.DUET_NATIVE_ENGINE || path.join(repoRoot, 'build/native/duet-native');

const HELP = `usage: duet retarget A.bvh [B.bvh ...] --scale 1.1,0.9 --out DIR [options]
  --target C=FILE         retarget character C (index or name) onto the rig in FILE (.glb, .gltf, .fbx, .bvh);
                          repeatable; writes NAME.glb and NAME.bvh on the rig (duet map shows the joint mapping)
  --prop FILE[:fixed|moving][:scale=C]   a prop (.glb/.gltf: its mesh's box, its node's motion; .bvh: one root):
                          moving (solved as a rigid body, scaled with character C when given) or fixed
                          (environment, never moves); default: moving when animated; repeatable;
                          writes NAME.glb (and NAME.bvh for a moving prop)
  --map C=mapping.json    character C's joint mapping (the JSON duet map prints) instead of the automatic one
  --limb-ik               put the rigs' ankles and wrists on the solved ones (two-bone IK; the knees and elbows
                          then take the solve's length residuals)
  --no-foot-lock          leave the rigs' legs as fitted (default: on a rig of other proportions than the capture's,
                          two-bone IK puts the ankles, and planted toes, on the solved ones: planted feet stand still)
  --segment-scale C=arms:1.1,legs:0.9   per-segment scale of character C (index or name); repeatable, comma list
${solverOptionHelp()}
  --fps F                 solver frame rate (default 30)
  --export-fps F          frame rate of the written BVH (default: the input's; the solved change is
                          interpolated onto those frames and added to the input motion)
  --start F --end F       first and last frame of the input to use
  --weight NAME=W         an energy term's weight (repeatable; the names the report's "weights" lists,
                          e.g. rigShape=1000): for tuning
  (--keyframes and --max-gap: one or the other; solver options above: core/solver/settings-schema.js)
  --engine wasm|native    solver engine: the WebAssembly module (default) or build/native/duet-native
  --take T                FBX: the animation stack to read, by index or name (default: the first)
  --report FILE           write the JSON report there
  --print-plants          print the detected foot-plant phases (character, joint, frames, seconds)`;

const SPEC = {
  ...solverOptionSpec(),
  scale: 'v',
  'segment-scale': 'v',
  fps: 'v',
  start: 'v',
  end: 'v',
  engine: 'v',
  take: 'v',
  'print-plants': 'flag',
  out: 'v',
  report: 'v',
  help: 'flag',
  quiet: 'flag',
  target: 'list',
  map: 'list',
  'limb-ik': 'flag',
  'no-foot-lock': 'flag',
  'export-fps': 'v',
  weight: 'list',
  prop: 'list',
};

export async function loadScene(files, readOptions = {}) {
  const characters = [];
  for (const file of files) {
    const scene = await readClipArg(file, readOptions);
    for (const c of scene.characters) characters.push({ ...c, source: { ...c.source, path: file } });
  }
  uniqueCharacterNames(characters);
  const scene = makeScene(characters);
  // a clip at another frame rate is resampled onto the scene's: say so, it changes its frames
  for (const r of scene.resampled)
    process.stderr.write(`duet: ${r.name} resampled from ${r.fromFps} to ${r.toFps} fps\n`);
  return scene;
}

function segmentScales(values, characters) {
  const out = characters.map(() => ({ spine: 1, head: 1, arms: 1, legs: 1 }));
  for (const item of values) {
    const m = /^([^=]+)=(.+)$/.exec(item);
    if (!m) throw new Error(`--segment-scale '${item}' is not C=segment:factor,...`);
    const c = characterIndex(m[1], characters, '--segment-scale');
    for (const part of m[2].split(',')) {
      const [seg, f] = part.split(':');
      if (!SEGMENTS.includes(seg))
        throw new Error(`--segment-scale: unknown segment '${seg}' (${SEGMENTS.join(', ')})`);
      out[c][seg] = numberOption(f, 'segment-scale', { min: 0.5, max: 1.5 });
    }
  }
  return out;
}

export function runNativeEngine(sceneBytes, settings, { quiet = false, repeat = 1, engine = NATIVE_ENGINE } = {}) {
  if (!fs.existsSync(engine))
    throw new Error(`the native engine is not built (${path.relative(process.cwd(), engine)}): run npm run build`);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-'));
  const sceneFile = path.join(dir, 'scene.bin'),
    settingsFile = path.join(dir, 'settings.txt'),
    outFile = path.join(dir, 'positions.bin');
  fs.writeFileSync(sceneFile, sceneBytes);
  fs.writeFileSync(settingsFile, settings);
  return new Promise((resolve, reject) => {
    const child = spawn(engine, ['solve', sceneFile, settingsFile, outFile, '--repeat', String(repeat)], {
      stdio: ['ignore', 'pipe', 'pipe'],
    });
    let stdout = '',
      stderr = '';
    child.stdout.on('data', (d) => {
      stdout += d;
    });
    child.stderr.on('data', (d) => {
      stderr += d;
      if (!quiet)
        for (const line of String(d).split('\n')) if (line.startsWith('progress')) process.stderr.write(`${line}\n`);
    });
    child.on('error', reject);
    child.on('close', (code) => {
      try {
        if (code !== 0)
          throw new Error(
            (
              stderr
                .split('\n')
                .filter((l) => l && !l.startsWith('progress'))
                .pop() || `native engine exited with ${code}`
            ).replace(/^duet-native solve: /, ''),
          );
        const buf = fs.readFileSync(outFile);
        resolve({
          report: JSON.parse(stdout),
          positions: new Float64Array(buf.buffer, buf.byteOffset, buf.byteLength / 8),
        });
      } catch (e) {
        reject(e);
      } finally {
        fs.rmSync(dir, { recursive: true, force: true });
      }
    });
  });
}

/** The same solve on the WebAssembly module, in this process (pthreads on worker threads). */
export async function runWasmEngine(sceneBytes, settings, { threads } = {}) {
  const module = await loadDuetModule({ poolSize: threads });
  try {
    const solver = createWasmSolver(module, sceneBytes);
    try {
      const out = solver.run(settings);
      return { report: out.report, positions: out.positions };
    } finally {
      solver.dispose();
    }
  } finally {
    disposeDuetModule(module);
  }
}

/**
 * The parsed options -> the settings object the engine gets for this solver input (the rig
 * weights of a rig scene under the user's --weight, core/rig/solve-defaults.js, as the editor).
 */
export function retargetSettings(o, input, { scale, segmentScale, threads }) {
  const solved = solverOptionValues(o);
  // a keyframe count lifts the gap limit (the count decides)
  const settings = {
    ...solved,
    scale,
    segmentScale,
    threads,
    maxGap: o.keyframes ? 1000000 : solved.maxGap,
    weights: { ...solved.weights, ...weightOptions(o.weight) },
  };
  return solveSettings(settings, input);
}

/** The command line -> parseArgs' object (the options retargetCommand reads). */
export const parseRetargetArgs = (args) => parseArgs(args, SPEC);

export async function retargetCommand(args) {
  const o = parseArgs(args, SPEC);
  if (o.help) {
    console.log(HELP);
    return 0;
  }
  if (!o._.length) throw new UsageError('name at least one clip (A.bvh B.bvh ...)');
  if (!o.out) throw new Error('--out DIR is required');
  const outputs = prepareOutputs({ folder: o.out, files: o.report ? [o.report] : [] }); // before the solve
  const engine = o.engine ?? 'wasm';
  if (!['native', 'wasm'].includes(engine)) throw new Error(`--engine must be native or wasm (got '${engine}')`);
  const solved = solverOptionValues(o);
  const method = solved.method;
  if (o.keyframes && o['max-gap']) throw new Error('give --keyframes or --max-gap, not both');

  const scene = await loadScene(
    o._,
    o.take === undefined ? {} : { take: /^\d+$/.test(o.take) ? Number(o.take) : o.take },
  );
  const C = scene.characters.length;
  const scale = o.scale
    ? o.scale.split(',').map((v) => numberOption(v, 'scale', { min: 0.5, max: 1.5 }))
    : scene.characters.map(() => 1);
  if (scale.length !== C) throw new Error(`--scale needs ${C} values, one per character (got ${scale.length})`);
  const segs = segmentScales(o['segment-scale'] ? o['segment-scale'].split(/;(?=[^,:]+=)/) : [], scene.characters);
  const fps = o.fps ? numberOption(o.fps, 'fps', { min: 1, max: 240 }) : 30;
  const exportFps = o['export-fps'] ? numberOption(o['export-fps'], 'export-fps', { min: 1, max: 240 }) : scene.fps;
  const start = o.start ? numberOption(o.start, 'start', { min: 0, max: scene.frameCount - 1, integer: true }) : 0;
  const end = o.end
    ? numberOption(o.end, 'end', { min: start, max: scene.frameCount - 1, integer: true })
    : scene.frameCount - 1;
  const threads = solved.threads ?? os.availableParallelism();
  const targets = await parseTargets(o.target, o.map, scene);
  scene.props = parseProps(o.prop, scene);
  const input = buildSolverInput(scene, { fps, start, end, targets });
  const settings = {
    ...retargetSettings(o, input, { scale, segmentScale: segs, threads }),
    pins: parsePins(o.pin, scene, input),
  };
  const P = scene.props.length;
  if (!o.quiet)
    process.stderr.write(
      `duet: ${C} characters${P ? `, ${P} prop${P > 1 ? 's' : ''}` : ''}, ${input.frames} frames at ${fps} fps, ` +
        `${input.vertices} vertices, engine ${engine}\n`,
    );
  const run = engine === 'native' ? runNativeEngine : runWasmEngine;
  const { report, positions } = await run(encodeSolverInput(input), settingsText(settings), {
    quiet: o.quiet,
    threads,
  });

  // every output is made in memory first, then staged: a failure leaves no half-written set of files
  const { characters: fitted, maxDeviationM } = retargetedCharacters(scene, input, positions, {
    scale,
    segmentScale: segs,
    exportFps,
    end,
  });
  const worstDeviation = maxDeviationM;
  const hasRigs = targets.some(Boolean);
  const rigs = hasRigs
    ? await rigOutputs(scene, input, positions, targets, {
        exportFps,
        end,
        plants: report.plants,
        scale,
        segmentScale: segs,
        outDir: o.out,
        limbIK: Boolean(o['limb-ik']),
        footLock: !o['no-foot-lock'],
      })
    : null;
  const files = fitted.filter((ch, c) => !targets[c]).map((ch) => [path.join(o.out, `${ch.name}.bvh`), writeBVH(ch)]);
  if (rigs) files.push(...rigs.files);
  const times = exportTimes(scene, input, { exportFps, end });
  for (const [name, bytes] of propFiles(exportedProps(input, positions, times), 1 / exportFps))
    files.push([path.join(o.out, name), bytes]);
  const written = files.map(([file, bytes]) => outputs.stage(file, bytes));
  const full = {
    method,
    solver: settings.solver,
    engine,
    threads: report.threads,
    frames: input.frames,
    fps,
    export: { fps: exportFps, frames: fitted[0]?.frameCount ?? 0 },
    cleanFootSkate: settings.cleanFootSkate,
    characters: scene.characters.map((ch, c) => ({
      name: ch.name,
      file: ch.source.path,
      scale: scale[c],
      segmentScale: segs[c],
      ...(rigs?.characters[c] ? { target: rigs.characters[c] } : {}),
    })),
    keyframes: report.keyframes,
    iterations: method === 'sp' ? { sp: settings.spIterations } : { lv0: settings.lv0, lv1: settings.lv1 },
    metrics: { ...report.metrics, exportMaxDeviationMm: worstDeviation * 1000 },
    naive: report.naive,
    fidelity: report.fidelity,
    ...(P
      ? {
          props: {
            ...report.props,
            list: scene.props.map((p) => ({ name: p.name, file: p.source.path, kind: p.kind, scaleWith: p.scaleWith })),
          },
        }
      : {}),
    balance: report.balance,
    ...(rigs ? { rigMetrics: rigs.metrics } : {}),
    timing: {
      ...report.timing,
      lv1MsPerFrameIteration:
        method === 'mr' && settings.lv1 > 0 ? report.timing.lv1Ms / (input.frames * settings.lv1) : null,
    },
    ...(settings.pins.length
      ? { pins: settings.pins.map((p) => ({ ...p, ...pinDistanceError(input, positions, p, settings) })) }
      : {}),
    weights: report.weights,
    stats: report.stats,
    plants: report.plants,
    windows: report.windows,
    outputs: written,
  };
  if (o.report) outputs.stageJSON(o.report, full);
  outputs.commit(); // every output made and checked: now they take their names
  if (o['print-plants']) {
    const v = input.vertexInfo;
    for (const [vertex, first, last] of report.plants) {
      const c = v.characterOf[vertex];
      const joint = scene.characters[c].joints[v.vertexJoint[vertex]].name;
      const seconds = `${(first / fps).toFixed(2)}-${(last / fps).toFixed(2)} s`;
      console.log(`plant ${scene.characters[c].name} ${joint}: frames ${first}-${last} (${seconds})`);
    }
  }
  if (!o.quiet) {
    const m = full.metrics;
    const f = report.fidelity;
    const skate = settings.cleanFootSkate ? 'removed: --clean-foot-skate' : 'kept; --clean-foot-skate removes it';
    process.stderr.write(
      `duet: the input's own foot skate inside its ${f.plantPhases} plant phases: ` +
        `mean ${f.inputFootSlideMm.toFixed(1)} mm, max ${f.inputFootSlideMaxMm.toFixed(1)} mm (${skate})\n`,
    );
    if (f.identity)
      process.stderr.write(
        `duet: every scale 1: the result is the input within ${f.identityMaxMm.toFixed(3)} mm ` +
          '(max over joints and frames)\n',
      );
    process.stderr.write(
      `duet: bone error ${m.boneErrorPct.toFixed(3)}% (naive ${full.naive.boneErrorPct.toFixed(3)}%), ` +
        `contact error ${m.contactErrorMm.toFixed(1)} mm (naive ${full.naive.contactErrorMm.toFixed(1)} mm), ` +
        `total ${report.timing.totalMs.toFixed(1)} ms; wrote ${written.join(', ')}\n`,
    );
    if (P) {
      const r = report.props.result,
        n = report.props.naive;
      process.stderr.write(
        `duet: props: contact points' distance change ${r.contactChangeMm.toFixed(1)} mm ` +
          `(naive ${n.contactChangeMm.toFixed(1)} mm, ${r.contactPairs} pairs), ` +
          `deepest capsule in a prop ${r.penetrationMaxMm.toFixed(1)} mm ` +
          `(input ${r.referencePenetrationMaxMm.toFixed(1)} mm), ` +
          `fixed props moved ${r.fixedDisplacementMaxMm.toFixed(2)} mm, ` +
          `moving props' rigidity ${r.rigidityMaxPct.toFixed(3)}%\n`,
      );
    }
    for (const [k, p] of (full.pins ?? []).entries())
      process.stderr.write(
        `duet: pin ${k + 1} (frames ${p.from}-${p.to}): distance held within ${p.meanMm.toFixed(1)} mm on average, ` +
          `${p.maxMm.toFixed(1)} mm at worst\n`,
      );
    if (settings.balance) {
      const b = report.balance.result;
      process.stderr.write(
        'duet: balance: centre of gravity over the support polygon in ' +
          `${(100 * b.supportedShare).toFixed(1)}% of ${b.frames} body-frames (worst ${b.worstMm.toFixed(1)} mm off; ` +
          `naive ${(100 * report.balance.naive.supportedShare).toFixed(1)}%)\n`,
      );
    }
    if (rigs) {
      const r = rigs.metrics;
      const bone = r.solved.boneError
        .map((b) => `${scene.characters[b.character].name} ${b.meanPct.toFixed(2)}% ` + `(max ${b.maxPct.toFixed(2)}%)`)
        .join(', ');
      const mm = (v, d = 1) => (v === null || v === undefined ? '-' : v.toFixed(d));
      process.stderr.write(
        `duet: on the rigs: contact error ${mm(r.result.contactErrorMm)} mm (naive rotation copy ` +
          `${mm(r.naive.contactErrorMm)} mm), bone error against the rigs' lengths ${bone}, foot slide ` +
          `${mm(r.result.footSlideMm, 2)} mm, deepest overlap ${mm(r.result.penetrationMaxMm)} mm ` +
          `(input ${mm(r.reference.penetrationMaxMm)} mm)\n`,
      );
    }
  }
  return 0;
}

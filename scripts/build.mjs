#!/usr/bin/env node
// Duet build: every artefact, incrementally. SPDX-License-Identifier: GPL-3.0-or-later
//
//   node scripts/build.mjs [--force] [--verbose] [--only=step,step] [--pool-size=N]
//
// Steps (each skipped when its inputs match the stamp in build/stamps/<step>.json):
//   spade-host  wasm/spade for the host (rustup's cargo)  -> build/spade-host/release/libduet_spade.a
//   spade-wasm  wasm/spade for wasm32 (Debian's cargo, -Zbuild-std, atomics+bulk-memory)
//               -> build/spade-wasm/wasm32-unknown-unknown/release/libduet_spade.a
//   native      CMake/Ninja Release in build/native: libduet_core.a, duet_tests (ctest), duet-native
//   wasm        emcmake CMake/Ninja in build/wasm -> public/wasm/{duet.js,duet.mjs,duet.wasm,duet.worker.js}
//   demo        node scripts/make-demo.mjs when public/demo is missing or older than core/demo/**
//   web         vite build --config web/vite.config.js into build/web when web/, core/ or public/ changed
// Settings: --pool-size=N or DUET_PTHREAD_POOL_SIZE (default 4): the WASM pthread pool when
// the loader does not pass Module.duetPoolSize. DUET_JOBS (default 2): parallel jobs.
// Logs of each tool go to build/logs/<step>.log; on failure the tail is printed, then one
// line "build: <step> failed: <reason>", and the exit status is 1.
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const B = (...p) => path.join(root, 'build', ...p);
const R = (...p) => path.join(root, ...p);

const args = process.argv.slice(2);
const flag = (name) => args.includes(`--${name}`);
const opt = (name) => {
  const a = args.find((x) => x.startsWith(`--${name}=`));
  return a ? a.slice(name.length + 3) : undefined;
};
for (const a of args) {
  if (!/^--(force|verbose|only=.+|pool-size=\d+|help)$/.test(a)) {
    console.error(`build: unknown argument ${a} (see the header of scripts/build.mjs)`);
    process.exit(2);
  }
}
if (flag('help')) {
  console.log(
    fs
      .readFileSync(fileURLToPath(import.meta.url), 'utf8')
      .split('\n')
      .slice(1, 20)
      .join('\n'),
  );
  process.exit(0);
}
const FORCE = flag('force');
const VERBOSE = flag('verbose');
const ONLY = opt('only') ? new Set(opt('only').split(',')) : null;
const POOL = opt('pool-size') || process.env.DUET_PTHREAD_POOL_SIZE || '4';
const JOBS = String(process.env.DUET_JOBS || 2);

class BuildError extends Error {}

// ---------------------------------------------------------------------------------------
// inputs and stamps

function walk(p, out, skip) {
  let st;
  try {
    st = fs.statSync(p);
  } catch {
    return out;
  }
  if (st.isDirectory()) {
    const base = path.basename(p);
    if (skip.has(base)) return out;
    for (const e of fs.readdirSync(p).sort()) walk(path.join(p, e), out, skip);
  } else if (st.isFile()) {
    out.push([path.relative(root, p), st.size, Math.floor(st.mtimeMs)]);
  }
  return out;
}

const SKIP = new Set(['node_modules', 'target', '.git', 'dist']);
function fingerprint(paths, extra = {}) {
  const files = [];
  for (const p of paths) walk(R(p), files, SKIP);
  const h = createHash('sha256');
  h.update(JSON.stringify(extra));
  for (const f of files) h.update(`${f[0]}\0${f[1]}\0${f[2]}\n`);
  return { hash: h.digest('hex'), files: files.length };
}

function newestMtime(paths) {
  const files = [];
  for (const p of paths) walk(R(p), files, SKIP);
  return files.reduce((m, f) => Math.max(m, f[2]), 0);
}

const stampFile = (step) => B('stamps', `${step}.json`);
function upToDate(step, fp, outputs) {
  if (FORCE) return false;
  try {
    const s = JSON.parse(fs.readFileSync(stampFile(step), 'utf8'));
    return s.hash === fp.hash && outputs.every((o) => fs.existsSync(o));
  } catch {
    return false;
  }
}
function stamp(step, fp) {
  fs.mkdirSync(B('stamps'), { recursive: true });
  fs.writeFileSync(stampFile(step), JSON.stringify({ hash: fp.hash, at: new Date().toISOString() }) + '\n');
}

// ---------------------------------------------------------------------------------------
// running tools

function run(step, cmd, argv, { cwd = root, env = {} } = {}) {
  fs.mkdirSync(B('logs'), { recursive: true });
  const log = B('logs', `${step}.log`);
  fs.appendFileSync(log, `\n$ ${cmd} ${argv.join(' ')}\n`);
  const r = spawnSync(cmd, argv, {
    cwd,
    env: { ...process.env, ...env },
    encoding: 'utf8',
    maxBuffer: 256 * 1024 * 1024,
    stdio: VERBOSE ? ['ignore', 'inherit', 'inherit'] : ['ignore', 'pipe', 'pipe'],
  });
  if (!VERBOSE) fs.appendFileSync(log, (r.stdout || '') + (r.stderr || ''));
  if (r.error) throw new BuildError(`cannot run ${cmd}: ${r.error.code || r.error.message}`);
  if (r.status !== 0) {
    if (!VERBOSE) {
      const tail = ((r.stdout || '') + (r.stderr || '')).trimEnd().split('\n').slice(-25).join('\n');
      console.error(tail);
    }
    throw new BuildError(
      `${path.basename(cmd)} exited with ${r.status ?? r.signal} (log: ${path.relative(root, log)})`,
    );
  }
  return r;
}

function which(cmd) {
  for (const dir of (process.env.PATH || '').split(path.delimiter)) {
    const p = path.join(dir, cmd);
    try {
      fs.accessSync(p, fs.constants.X_OK);
      return p;
    } catch {
      /* next */
    }
  }
  return null;
}

function version(cmd, argv = ['--version']) {
  const r = spawnSync(cmd, argv, { encoding: 'utf8', env: { ...process.env, NODE_PATH: nodePath() } });
  return r.status === 0 ? (r.stdout || r.stderr).split('\n')[0].trim() : 'unavailable';
}

function nodePath() {
  const parts = (process.env.NODE_PATH || '').split(path.delimiter).filter(Boolean);
  if (!parts.includes('/usr/share/nodejs')) parts.push('/usr/share/nodejs'); // Debian's acorn for emcc
  return parts.join(path.delimiter);
}

function copyIfChanged(src, dst) {
  const a = fs.readFileSync(src);
  if (fs.existsSync(dst) && a.equals(fs.readFileSync(dst))) return false;
  fs.mkdirSync(path.dirname(dst), { recursive: true });
  fs.writeFileSync(dst, a);
  return true;
}

// ---------------------------------------------------------------------------------------
// the tools

const home = os.homedir();
const rustupCargo = [
  process.env.CARGO_HOME && path.join(process.env.CARGO_HOME, 'bin', 'cargo'),
  path.join(home, '.cargo', 'bin', 'cargo'),
].find((p) => p && fs.existsSync(p));
const hostCargo = rustupCargo || which('cargo');
const debCargo = '/usr/bin/cargo';
const debRustc = '/usr/bin/rustc';
const debEnv = {
  // Debian's toolchain first: rustup's ~/.cargo/bin would otherwise shadow it.
  PATH: `/usr/bin:${process.env.PATH}`,
  RUSTC: debRustc,
  RUSTC_BOOTSTRAP: '1',
  RUSTFLAGS: '-C target-feature=+atomics,+bulk-memory -C target-cpu=mvp',
  CARGO_TERM_COLOR: 'never',
};

const SPADE_INPUTS = ['wasm/spade/Cargo.toml', 'wasm/spade/Cargo.lock', 'wasm/spade/src'];
const spadeHostLib = B('spade-host', 'release', 'libduet_spade.a');
const spadeWasmLib = B('spade-wasm', 'wasm32-unknown-unknown', 'release', 'libduet_spade.a');
// the settings schema, the boundary's codes and their generator make the engine's generated headers
const ENGINE_INPUTS = [
  'wasm/CMakeLists.txt',
  'wasm/cmake',
  'wasm/src',
  'wasm/tools',
  'core/solver/settings-schema.js',
  'core/solver/settings-weights.js',
  'core/solver/engine-codes.js',
  'core/solver/scene-codec.js',
  'scripts/gen-engine-headers.mjs',
  'scripts/scene-sections-cpp.mjs',
];

const steps = [
  {
    name: 'spade-host',
    outputs: [spadeHostLib],
    inputs: () => fingerprint(SPADE_INPUTS, { tool: hostCargo && version(hostCargo) }),
    build() {
      if (!hostCargo) throw new BuildError('cargo not found (run scripts/setup.sh)');
      run('spade-host', hostCargo, ['build', '--release', '-j', JOBS, '--target-dir', B('spade-host')], {
        cwd: R('wasm/spade'),
        env: { CARGO_TERM_COLOR: 'never' },
      });
    },
  },
  {
    name: 'spade-wasm',
    outputs: [spadeWasmLib],
    inputs: () => fingerprint(SPADE_INPUTS, { tool: version(debRustc), flags: debEnv.RUSTFLAGS }),
    build() {
      if (!fs.existsSync(debCargo) || !fs.existsSync(debRustc)) {
        throw new BuildError(
          'Debian cargo/rustc missing (apt-get install rustc-web cargo-web rust-web-src lld-22; scripts/setup.sh does)',
        );
      }
      run(
        'spade-wasm',
        debCargo,
        [
          '-Zbuild-std=std,panic_abort',
          'rustc',
          '--release',
          '-j',
          JOBS,
          '--target',
          'wasm32-unknown-unknown',
          '--lib',
          '--crate-type',
          'staticlib',
          '--target-dir',
          B('spade-wasm'),
        ],
        { cwd: R('wasm/spade'), env: debEnv },
      );
    },
  },
  {
    name: 'native',
    outputs: [B('native', 'duet-native'), B('native', 'libduet_core.a')],
    inputs: () =>
      fingerprint([...ENGINE_INPUTS, 'wasm/tests', 'build/spade-host/release/libduet_spade.a'], {
        cxx: version('c++'),
        cmake: version('cmake'),
      }),
    build() {
      const dir = B('native');
      const cacheOk =
        fs.existsSync(path.join(dir, 'build.ninja')) &&
        fs.readFileSync(path.join(dir, 'CMakeCache.txt'), 'utf8').includes(`DUET_SPADE_LIB:FILEPATH=${spadeHostLib}`);
      if (!cacheOk) {
        run('native', 'cmake', [
          '-S',
          R('wasm'),
          '-B',
          dir,
          '-G',
          'Ninja',
          '-DCMAKE_BUILD_TYPE=Release',
          `-DDUET_SPADE_LIB=${spadeHostLib}`,
          '-DDUET_BUILD_TESTS=ON',
        ]);
      }
      run('native', 'cmake', ['--build', dir, '-j', JOBS]);
    },
  },
  {
    name: 'wasm',
    outputs: ['duet.js', 'duet.mjs', 'duet.wasm', 'duet.worker.js', 'package.json'].map((f) => R('public', 'wasm', f)),
    inputs: () =>
      fingerprint([...ENGINE_INPUTS, 'build/spade-wasm/wasm32-unknown-unknown/release/libduet_spade.a'], {
        emcc: version('emcc'),
        pool: POOL,
      }),
    build() {
      if (!which('emcc') || !which('emcmake'))
        throw new BuildError('emcc not found (apt-get install emscripten; scripts/setup.sh does)');
      const dir = B('wasm');
      const env = { NODE_PATH: nodePath() };
      const cache = fs.existsSync(path.join(dir, 'CMakeCache.txt'))
        ? fs.readFileSync(path.join(dir, 'CMakeCache.txt'), 'utf8')
        : '';
      if (
        !fs.existsSync(path.join(dir, 'build.ninja')) ||
        !cache.includes(`DUET_SPADE_LIB:FILEPATH=${spadeWasmLib}`) ||
        !cache.includes(`DUET_PTHREAD_POOL_SIZE:STRING=${POOL}\n`)
      ) {
        run(
          'wasm',
          'emcmake',
          [
            'cmake',
            '-S',
            R('wasm'),
            '-B',
            dir,
            '-G',
            'Ninja',
            '-DCMAKE_BUILD_TYPE=Release',
            `-DDUET_SPADE_LIB=${spadeWasmLib}`,
            `-DDUET_PTHREAD_POOL_SIZE=${POOL}`,
          ],
          { env },
        );
      }
      run('wasm', 'cmake', ['--build', dir, '-j', JOBS], { env });
      for (const f of ['duet.js', 'duet.wasm', 'duet.worker.js'])
        copyIfChanged(path.join(dir, f), R('public', 'wasm', f));
      // duet.mjs: the same script as an ES module, for module workers under a CSP without
      // 'unsafe-eval' (a module worker cannot importScripts). The pthread workers keep duet.js.
      const mjs = fs.readFileSync(path.join(dir, 'duet.js'), 'utf8') + '\nexport default createDuetModule;\n';
      const mjsPath = R('public', 'wasm', 'duet.mjs');
      if (!fs.existsSync(mjsPath) || fs.readFileSync(mjsPath, 'utf8') !== mjs) fs.writeFileSync(mjsPath, mjs);
      // The repo is "type": "module"; Node must load the Emscripten output as CommonJS.
      fs.writeFileSync(R('public', 'wasm', 'package.json'), '{ "type": "commonjs" }\n');
    },
  },
  {
    name: 'demo',
    custom: true,
    build() {
      const script = [R('scripts', 'make-demo.mjs'), R('public', 'make-demo.mjs')].find((p) => fs.existsSync(p));
      if (!script) return 'skipped: scripts/make-demo.mjs does not exist yet';
      const out = R('public', 'demo');
      const inputsAt = Math.max(newestMtime(['core/demo', path.relative(root, script)]), 0);
      if (!FORCE && fs.existsSync(out) && newestMtime(['public/demo']) >= inputsAt) return 'up to date';
      run('demo', process.execPath, [script]);
      return 'built';
    },
  },
  {
    name: 'web',
    custom: true,
    build() {
      const config = R('web', 'vite.config.js');
      if (!fs.existsSync(config)) return 'skipped: web/vite.config.js does not exist yet';
      const vite = R('node_modules', 'vite', 'bin', 'vite.js');
      if (!fs.existsSync(vite)) throw new BuildError('node_modules/vite missing (run scripts/setup.sh)');
      const fp = fingerprint(['web', 'core', 'public', 'package-lock.json'], { node: process.version });
      if (upToDate('web', fp, [B('web', 'index.html')])) return 'up to date';
      run('web', process.execPath, [vite, 'build', '--config', config, '--outDir', B('web'), '--emptyOutDir'], {
        env: { NODE_ENV: 'production' },
      });
      stamp('web', fingerprint(['web', 'core', 'public', 'package-lock.json'], { node: process.version }));
      return 'built';
    },
  },
];

// ---------------------------------------------------------------------------------------

const t0 = performance.now();
let failed = false;
for (const step of steps) {
  if (ONLY && !ONLY.has(step.name)) continue;
  const ts = performance.now();
  let what;
  try {
    if (step.custom) {
      what = step.build();
    } else {
      const fp = step.inputs();
      if (upToDate(step.name, fp, step.outputs)) {
        what = 'up to date';
      } else {
        step.build();
        for (const o of step.outputs)
          if (!fs.existsSync(o)) throw new BuildError(`expected output ${path.relative(root, o)} is missing`);
        stamp(step.name, step.inputs()); // re-read: the build itself may touch inputs (Cargo.lock)
        what = 'built';
      }
    }
  } catch (e) {
    console.error(`build: ${step.name} failed: ${e instanceof BuildError ? e.message : e.stack || e}`);
    failed = true;
    break;
  }
  console.log(`build: ${step.name.padEnd(10)} ${what} (${((performance.now() - ts) / 1000).toFixed(1)} s)`);
}
if (failed) process.exit(1);
console.log(`build: done in ${((performance.now() - t0) / 1000).toFixed(1)} s`);

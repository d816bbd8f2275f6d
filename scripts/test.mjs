#!/usr/bin/env node
// Duet test runner (what `npm test` runs after setup and build).
// SPDX-License-Identifier: GPL-3.0-or-later
//
//   node scripts/test.mjs [--only=suite,suite]
//   suites: native, format, lint, core, server, server-pg, cross, robustness, wasm-js, e2e
//
// In order: ctest in build/native (GoogleTests); clang-format --dry-run --Werror over the C++ of
// wasm/src, wasm/tests and wasm/tools (wasm/.clang-format; one test per file) and the line limit
// over the source ESLint does not read (scripts/line-limit.mjs); ESLint and Prettier over
// the JavaScript (lintSuite); node --test over the *.test.js files under
// core/test, server/test, tests/cross, tests/robustness and wasm/test-js (one suite each; the files are
// collected here since Node 20's --test does not expand globs); the Playwright end-to-end
// tests tests/e2e/*.test.js, one file at a time (--test-concurrency=1). server-pg runs server/test
// again on PostgreSQL + SeaweedFS's S3 (started here, in temp folders on loopback ports, stopped
// at the end; the suite fails if they cannot start), less the files about the embedded store
// alone, plus server/test-studio (several server processes on that shared store). A failing suite does
// not stop the others. At the end: one line per suite, then exactly one line
//   N passed, N failed[, N skipped]
// and the exit status is 1 if anything failed, a suite could not run, or no test ran at all.
// Machine-readable results: build/test-results/ (ctest JUnit XML, node TAP).
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { LINE_LIMIT, checkedFiles, longLines } from './line-limit.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const results = path.join(root, 'build', 'test-results');
fs.mkdirSync(results, { recursive: true });

const onlyArg = process.argv.find((a) => a.startsWith('--only='));
const ONLY = onlyArg ? new Set(onlyArg.slice(7).split(',')) : null;
const SUITE_TIMEOUT_MS = Number(process.env.DUET_SUITE_TIMEOUT_MS || 30 * 60 * 1000);

function collect(dir, out = []) {
  let entries;
  try {
    entries = fs.readdirSync(dir, { withFileTypes: true });
  } catch {
    return out;
  }
  for (const e of entries.sort((a, b) => a.name.localeCompare(b.name))) {
    if (e.name.startsWith('.') || e.name === 'node_modules') continue;
    const p = path.join(dir, e.name);
    if (e.isDirectory()) collect(p, out);
    else if (e.isFile() && e.name.endsWith('.test.js')) out.push(p);
  }
  return out;
}

let current = null; // the running suite's process, stopped with us
for (const sig of ['SIGINT', 'SIGTERM', 'SIGHUP']) {
  process.on(sig, () => {
    if (current) current.kill('SIGTERM');
    process.exit(1);
  });
}

function run(cmd, args, opts = {}) {
  return new Promise((resolve) => {
    const child = spawn(cmd, args, { cwd: root, stdio: ['ignore', 'inherit', 'inherit'], ...opts });
    current = child;
    const timer = setTimeout(() => {
      console.error(`test: ${path.basename(cmd)} timed out after ${SUITE_TIMEOUT_MS / 1000} s, stopping it`);
      child.kill('SIGTERM');
      setTimeout(() => child.kill('SIGKILL'), 10000).unref();
    }, SUITE_TIMEOUT_MS);
    child.on('error', (err) => {
      clearTimeout(timer);
      resolve({ code: -1, error: err });
    });
    child.on('exit', (code, signal) => {
      clearTimeout(timer);
      current = null;
      resolve({ code: code ?? 1, signal });
    });
  });
}

function attr(xml, tag, name) {
  const m = new RegExp(`<${tag}\\b[^>]*\\b${name}="(\\d+)"`).exec(xml);
  return m ? Number(m[1]) : 0;
}

async function ctestSuite() {
  const dir = path.join(root, 'build', 'native');
  if (!fs.existsSync(path.join(dir, 'CTestTestfile.cmake'))) {
    return { error: 'build/native has no tests: run node scripts/build.mjs' };
  }
  const junit = path.join(results, 'ctest.xml');
  fs.rmSync(junit, { force: true });
  const r = await run('ctest', [
    '--test-dir',
    dir,
    '--output-on-failure',
    '--no-tests=error',
    '--output-junit',
    junit,
    '-j',
    process.env.DUET_JOBS || '2',
  ]);
  if (r.error) return { error: `cannot run ctest: ${r.error.code || r.error.message}` };
  if (!fs.existsSync(junit)) return { error: `ctest exited with ${r.code} and wrote no results` };
  const xml = fs.readFileSync(junit, 'utf8');
  const tests = attr(xml, 'testsuite', 'tests');
  const failed = attr(xml, 'testsuite', 'failures') + attr(xml, 'testsuite', 'errors');
  const skipped = attr(xml, 'testsuite', 'skipped') + attr(xml, 'testsuite', 'disabled');
  const res = { passed: tests - failed - skipped, failed, skipped };
  if (r.code !== 0 && failed === 0) res.error = `ctest exited with ${r.code}`;
  return res;
}

// The engine's C++ against wasm/.clang-format: one test per file, failed if clang-format would
// change it (its messages name the lines); then one test per file of scripts/line-limit.mjs's,
// failed by a line over the limit (the JavaScript's is ESLint's max-len, in the lint suite).
async function formatSuite() {
  const files = [];
  for (const dir of ['src', 'tests', 'tools']) {
    const walk = (d) => {
      for (const e of fs.readdirSync(d, { withFileTypes: true })) {
        const p = path.join(d, e.name);
        if (e.isDirectory()) walk(p);
        else if (/\.(cpp|h)$/.test(e.name)) files.push(p);
      }
    };
    walk(path.join(root, 'wasm', dir));
  }
  let failed = 0;
  for (const f of files.sort()) {
    const r = await run('clang-format', ['--dry-run', '--Werror', '--ferror-limit=3', path.relative(root, f)]);
    if (r.error) {
      const why = r.error.code || r.error.message;
      return { error: `cannot run clang-format: ${why} (apt-get install clang-format; scripts/setup.sh does)` };
    }
    if (r.code !== 0) failed += 1;
  }
  const limited = checkedFiles();
  for (const f of limited) {
    const long = longLines(f);
    for (const { line, length } of long)
      console.log(`line-limit: ${f}:${line} has ${length} characters (${LINE_LIMIT})`);
    if (long.length) failed += 1;
  }
  return { passed: files.length + limited.length - failed, failed, skipped: 0 };
}

// ESLint (eslint.config.js) and Prettier (.prettierrc.json) over the JavaScript of LINT_DIRS
// (Prettier over the TypeScript declarations too): one test per file and tool, failed if ESLint
// reports anything (a warning too) or Prettier would change the file; and one test for tsc over
// the typed boundary (tests/types/tsconfig.json). Findings print as file:line:col message (rule).
const LINT_DIRS = ['core', 'web', 'server', 'bin', 'bench', 'scripts', 'tests'];

function lintFiles(pattern = /\.(js|jsx|mjs|cjs)$/) {
  const files = [path.join(root, 'eslint.config.js')];
  const walk = (d) => {
    for (const e of fs.readdirSync(d, { withFileTypes: true })) {
      if (e.name.startsWith('.') || e.name === 'node_modules' || e.name === 'fixtures') continue;
      const p = path.join(d, e.name);
      if (e.isDirectory()) walk(p);
      else if (pattern.test(e.name)) files.push(p);
    }
  };
  for (const dir of LINT_DIRS) walk(path.join(root, dir));
  return files.sort().map((f) => path.relative(root, f));
}

async function lintSuite() {
  const files = lintFiles();
  const bin = (name) => path.join(root, 'node_modules', '.bin', name);
  const report = path.join(results, 'eslint.json');
  fs.rmSync(report, { force: true });
  const es = await run(bin('eslint'), ['--max-warnings', '0', '--format', 'json', '--output-file', report, ...files]);
  if (es.error) return { error: `cannot run eslint: ${es.error.code || es.error.message} (npm ci installs it)` };
  if (!fs.existsSync(report)) return { error: `eslint exited with ${es.code} and wrote no results` };
  let failed = 0;
  for (const r of JSON.parse(fs.readFileSync(report, 'utf8'))) {
    if (!r.messages.length) continue;
    failed += 1;
    for (const m of r.messages) {
      console.log(
        `eslint: ${path.relative(root, r.filePath)}:${m.line}:${m.column} ${m.message} (${m.ruleId ?? 'parse'})`,
      );
    }
  }
  const listed = path.join(results, 'prettier.txt');
  const out = fs.openSync(listed, 'w');
  const typed = lintFiles(/\.ts$/).filter((f) => f !== 'eslint.config.js');
  const pr = await run(bin('prettier'), ['--list-different', ...files, ...typed], {
    stdio: ['ignore', out, 'inherit'],
  });
  fs.closeSync(out);
  if (pr.error) return { error: `cannot run prettier: ${pr.error.code || pr.error.message} (npm ci installs it)` };
  const unformatted = fs.readFileSync(listed, 'utf8').split('\n').filter(Boolean);
  for (const f of unformatted) console.log(`prettier: ${f} is not formatted (npx prettier --write ${f})`);
  if (pr.code > 1) return { error: `prettier exited with ${pr.code}` };
  failed += unformatted.length;
  const tsc = await run(bin('tsc'), ['-p', path.join('tests', 'types', 'tsconfig.json')]);
  if (tsc.error) return { error: `cannot run tsc: ${tsc.error.code || tsc.error.message} (npm ci installs it)` };
  if (tsc.code !== 0) failed += 1;
  return { passed: 2 * files.length + typed.length + 1 - failed, failed, skipped: 0 };
}

function parseTap(file) {
  const text = fs.existsSync(file) ? fs.readFileSync(file, 'utf8') : '';
  const num = (k) => {
    const all = [...text.matchAll(new RegExp(`^# ${k} (\\d+)$`, 'gm'))];
    return all.length ? Number(all[all.length - 1][1]) : null;
  };
  const pass = num('pass');
  if (pass === null) return null;
  return {
    passed: pass,
    failed: (num('fail') || 0) + (num('cancelled') || 0),
    skipped: (num('skipped') || 0) + (num('todo') || 0),
  };
}

async function nodeSuite(name, files, extra = [], env = null) {
  if (files.length === 0) return { none: true };
  const tap = path.join(results, `${name}.tap`);
  fs.rmSync(tap, { force: true });
  const r = await run(
    process.execPath,
    [
      '--test',
      ...extra,
      '--test-reporter=spec',
      '--test-reporter-destination=stdout',
      '--test-reporter=tap',
      `--test-reporter-destination=${tap}`,
      ...files.map((f) => path.relative(root, f)),
    ],
    env ? { env: { ...process.env, ...env } } : {},
  );
  if (r.error) return { error: `cannot run node: ${r.error.message}` };
  const counts = parseTap(tap);
  if (!counts) return { error: `node --test exited with ${r.code ?? r.signal} and reported no counts` };
  if (r.code !== 0 && counts.failed === 0) counts.error = `node --test exited with ${r.code}`;
  return counts;
}

// About the embedded store only: its promises-fs (disk-full), its SQLite file (kill: SIGKILL
// and reopen; server/test-studio has the studio store's), its SQLite history.
const EMBEDDED_ONLY = new Set(['disk-full.test.js', 'kill.test.js', 'persistence-sqlite.test.js']);

async function studioSuite() {
  const { startStudioServices } = await import('../tests/services/studio.js');
  const t0 = performance.now();
  const services = await startStudioServices();
  console.log(
    `test: PostgreSQL at ${services.pg.url}, S3 at ${services.s3.endpoint} ` +
      `(started in ${((performance.now() - t0) / 1000).toFixed(1)} s)`,
  );
  try {
    const files = [
      ...collect(path.join(root, 'server', 'test')).filter((f) => !EMBEDDED_ONLY.has(path.basename(f))),
      ...collect(path.join(root, 'server', 'test-studio')),
    ];
    return await nodeSuite('server-pg', files, [], { ...services.env, DUET_TEST_STORE: 'pg-s3' });
  } finally {
    await services.stop();
  }
}

const suites = [
  ['native', 'ctest (GoogleTest, build/native)', ctestSuite],
  ['format', 'clang-format (wasm/src, wasm/tests, wasm/tools), line limit (scripts/line-limit.mjs)', formatSuite],
  ['lint', 'ESLint + Prettier (core, web, server, bin, bench, scripts, tests)', lintSuite],
  ['core', 'core/test', () => nodeSuite('core', collect(path.join(root, 'core', 'test')))],
  ['server', 'server/test', () => nodeSuite('server', collect(path.join(root, 'server', 'test')))],
  ['server-pg', 'server/test + server/test-studio on PostgreSQL + S3 (SeaweedFS)', studioSuite],
  ['cross', 'tests/cross', () => nodeSuite('cross', collect(path.join(root, 'tests', 'cross')))],
  [
    'robustness',
    'tests/robustness (generated corpus)',
    () => nodeSuite('robustness', collect(path.join(root, 'tests', 'robustness'))),
  ],
  ['wasm-js', 'wasm/test-js', () => nodeSuite('wasm-js', collect(path.join(root, 'wasm', 'test-js')))],
  [
    'e2e',
    'tests/e2e (Playwright, Chromium)',
    () =>
      nodeSuite(
        'e2e',
        collect(path.join(root, 'tests', 'e2e')).filter((f) => path.dirname(f) === path.join(root, 'tests', 'e2e')),
        ['--test-concurrency=1'],
      ),
  ],
];

const summary = [];
for (const [name, label, fn] of suites) {
  if (ONLY && !ONLY.has(name)) continue;
  console.log(`\n=== ${label} ===`);
  const t0 = performance.now();
  let res;
  try {
    res = await fn();
  } catch (e) {
    res = { error: e.stack || String(e) };
  }
  res.seconds = (performance.now() - t0) / 1000;
  summary.push([name, res]);
}

let passed = 0,
  failed = 0,
  skipped = 0;
console.log('\n=== summary ===');
for (const [name, r] of summary) {
  if (r.none) {
    console.log(`  ${name.padEnd(9)} no test files`);
    continue;
  }
  const p = r.passed || 0,
    f = r.failed || 0,
    s = r.skipped || 0;
  passed += p;
  failed += f;
  skipped += s;
  let line = `  ${name.padEnd(9)} ${p} passed, ${f} failed${s ? `, ${s} skipped` : ''} (${r.seconds.toFixed(1)} s)`;
  if (r.error) {
    line += `  ERROR: ${r.error}`;
    if (f === 0) failed += 1; // a suite that could not run counts as a failure
  }
  console.log(line);
}
if (passed + failed === 0) console.log('  no test ran');
console.log(`${passed} passed, ${failed} failed${skipped ? `, ${skipped} skipped` : ''}`);
process.exit(failed > 0 || passed === 0 ? 1 : 0);

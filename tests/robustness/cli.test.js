// The duet CLI on the robustness corpus and on careless command lines: exit 0, or exit 1 with
// one line naming the file (2 for usage); never a crash, a stack trace, a hang or a NaN; the
// outputs checked before the solve and written all or nothing.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawn } from 'node:child_process';
import { makeCorpus } from '../../scripts/make-robustness-corpus.mjs';
import { parseBVH } from '../../core/formats/bvh.js';
import { prepareOutputs } from '../../bin/commands/outputs.js';
import { cmuTakes, repoRoot } from '../data-dir.js';

const CLI_MS = 60000;
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-robust-cli-'));
const corpus = makeCorpus(path.join(tmp, 'corpus'), { seed: Number(process.env.DUET_CORPUS_SEED || 1) });
const [A, B] = cmuTakes()[0];

function cli(args) {
  return new Promise((resolve) => {
    const child = spawn(process.execPath, [path.join(repoRoot, 'bin/duet.js'), ...args], {
      stdio: ['ignore', 'pipe', 'pipe'],
    });
    let stdout = '',
      stderr = '';
    child.stdout.on('data', (d) => {
      stdout += d;
    });
    child.stderr.on('data', (d) => {
      stderr += d;
    });
    const timer = setTimeout(() => child.kill('SIGKILL'), CLI_MS);
    child.on('close', (status, signal) => {
      clearTimeout(timer);
      resolve({ status, signal, stdout, stderr });
    });
  });
}

/** The one error line of a failed run, with no stack trace. */
function oneErrorLine(r) {
  const lines = r.stderr.split('\n').filter((l) => l && !l.startsWith('progress') && !l.startsWith('duet: '));
  assert.equal(lines.length, 1, `one error line: ${r.stderr}`);
  assert.doesNotMatch(r.stderr, /\n\s+at |node:internal|FATAL/);
  return lines[0];
}

// every hand case and every eighth mutant through `duet info`, two at a time
const picked = corpus.cases.filter((c, i) => c.from === 'hand' || i % 8 === 0);
test(`duet info on ${picked.length} corpus cases: exit 0, or 1 with a line naming the file`, async () => {
  const queue = picked.slice();
  const failures = [];
  const work = async () => {
    for (let c; (c = queue.shift());) {
      const file = path.join(corpus.dir, c.file);
      const r = await cli(['info', file]);
      try {
        assert.equal(r.signal, null, `killed by ${r.signal} (hang or crash)`);
        if (c.expect === 'error' || r.status !== 0) {
          assert.equal(r.status, 1, `exit ${r.status}: ${r.stderr}`);
          assert.ok(oneErrorLine(r).startsWith(`duet info: ${file}`), r.stderr);
          if (c.reason) assert.match(r.stderr, new RegExp(c.reason));
        } else {
          assert.ok(
            r.stdout
              .split('\n')
              .filter(Boolean)
              .every((l) => l.startsWith(`${file}: `)),
            r.stdout,
          );
          assert.doesNotMatch(r.stdout, /NaN|Infinity/);
        }
      } catch (e) {
        failures.push(`${c.file}: ${e.message}`);
      }
    }
  };
  await Promise.all([work(), work()]);
  assert.deepEqual(failures, []);
});

test('duet info counts joints as the server does (End Sites apart)', async () => {
  const r = await cli(['info', A]);
  assert.equal(r.status, 0, r.stderr);
  assert.match(r.stdout, /: 31 joints, 7 end sites, \d+ frames at 120\.00 fps/);
});

const native = ['--engine', 'native', '--threads', '1', '--lv0', '3', '--lv1', '2'];

test('duet retarget --engine native: a 60 fps clip beside a 120 fps one keeps its own speed', async () => {
  // B at 60 fps: every other frame line, twice the frame time
  const text = fs.readFileSync(B, 'utf8').split('\n');
  const at = text.findIndex((l) => l.startsWith('Frame Time'));
  const rows = text
    .slice(at + 1)
    .filter(Boolean)
    .filter((_, i) => i % 2 === 0);
  const slow = path.join(tmp, 'slow60.bvh');
  const header = text.slice(0, at - 1);
  fs.writeFileSync(slow, [...header, `Frames: ${rows.length}`, 'Frame Time: .0166667', ...rows, ''].join('\n'));
  const out = path.join(tmp, 'mixed');
  const r = await cli(['retarget', A, slow, '--scale', '1,1', '--end', '240', '--out', out, ...native]);
  assert.equal(r.status, 0, r.stderr);
  assert.match(r.stderr, /2 characters, 61 frames at 30 fps/);
  assert.match(r.stderr, /duet: slow60 resampled from 60 to 120 fps/);
  const orig = parseBVH(fs.readFileSync(B), { file: 'B.bvh' });
  const res = parseBVH(fs.readFileSync(path.join(out, 'slow60.bvh')), { file: 'slow60.bvh', keepRestFrame: true });
  assert.doesNotMatch(fs.readFileSync(path.join(out, 'slow60.bvh'), 'utf8'), /NaN|Infinity/);
  // The export has the scene's frame rate (120 fps: slow60 was resampled to it), so the result's
  // root at frame k is where the original 120 fps take's root is at frame k (the first line of
  // the result is the rest frame; scale 1 keeps the motion; the 60 fps copy lost every other line).
  assert.ok(Math.abs(res.frameTime - 1 / 120) < 1e-6, `frame time ${res.frameTime}`);
  let worst = 0;
  for (let k = 0; k < 240; k++) {
    for (const a of [0, 2]) {
      const d = res.motion[(k + 1) * res.channelCount + a] - orig.motion[k * orig.channelCount + a];
      worst = Math.max(worst, Math.abs(d));
    }
  }
  assert.ok(worst * orig.unitMeters < 0.05, `root off by ${(worst * orig.unitMeters * 1000).toFixed(0)} mm`);
});

test('duet retarget: a bad clip is exit 1 naming it, and nothing is written', async () => {
  const bad = path.join(corpus.dir, 'value-1e308.bvh');
  const out = path.join(tmp, 'never');
  const r = await cli(['retarget', A, bad, '--out', out, ...native]);
  assert.equal(r.status, 1, r.stderr);
  assert.match(oneErrorLine(r), /value-1e308\.bvh:\d+: expected a value from -1000000 to 1000000/);
  assert.equal(fs.existsSync(out), false, 'no output folder made');
});

test('duet retarget: an output folder that is a file, or a report under a file, fails before the solve', async () => {
  const file = path.join(tmp, 'a-file');
  fs.writeFileSync(file, 'x');
  const bad = [
    ['--out', file],
    ['--out', path.join(file, 'sub')],
    ['--out', path.join(tmp, 'ok'), '--report', path.join(file, 'r.json')],
  ];
  for (const args of bad) {
    const r = await cli(['retarget', A, B, ...args, ...native]);
    assert.equal(r.status, 1, r.stderr);
    assert.match(oneErrorLine(r), /a-file.*(is a file|cannot be made)/);
    assert.doesNotMatch(r.stderr, /2 characters/, 'no solve was started');
    assert.equal(fs.existsSync(path.join(tmp, 'ok')), false);
  }
});

test('outputs are staged: a report that fails its check leaves none of the BVH files behind', () => {
  const dir = path.join(tmp, 'staged');
  const outputs = prepareOutputs({ folder: dir, files: [path.join(dir, 'report.json')] });
  outputs.stage(path.join(dir, 'a.bvh'), 'HIERARCHY\n');
  outputs.stage(path.join(dir, 'b.bvh'), 'HIERARCHY\n');
  assert.throws(
    () => outputs.stageJSON(path.join(dir, 'report.json'), { metrics: { boneErrorPct: NaN } }),
    /report\.json: not written: metrics\.boneErrorPct is not a finite number/,
  );
  assert.throws(() => outputs.stage(path.join(dir, 'c.bvh'), '0 NaN 1\n'), /c\.bvh: not written/);
  outputs.discard();
  assert.deepEqual(fs.readdirSync(dir), [], 'no final and no temporary file');
  const ok = prepareOutputs({ folder: dir });
  ok.stage(path.join(dir, 'a.bvh'), 'x');
  assert.deepEqual(
    fs.readdirSync(dir).filter((f) => f === 'a.bvh'),
    [],
    'not under its name before commit',
  );
  ok.commit();
  assert.deepEqual(fs.readdirSync(dir), ['a.bvh']);
});

test.after(() => fs.rmSync(tmp, { recursive: true, force: true }));

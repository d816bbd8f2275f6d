// duet batch on the job queue: the CMU pairs (read in place, never copied) queued in
// PostgreSQL, two `duet worker`s, one SIGKILLed mid-job. Every take ends with exactly one
// result, identical to `duet retarget`'s for the same settings; the killed job was retried.
import { test, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawn, spawnSync } from 'node:child_process';
import { cmuDir, cmuTakes } from '../../tests/data-dir.js';
import { repoRoot } from '../test/helpers.js';
import { namespace } from './servers.js';
import { recipeArgs } from '../../bin/batch/takes.js';
import { openResults } from '../../bin/batch/queue.js';
import { settingsFromEnv } from '../settings.js';

const duet = path.join(repoRoot, 'bin', 'duet.js');
const native = path.join(repoRoot, 'build', 'native', 'duet-native');
const ns = namespace();
// A killed worker's job comes back after JOB_EXPIRE_SECONDS: short here, yet well above one take's
// solve on a busy machine (a live job taken for dead would be run twice, which is allowed but slow).
const env = {
  ...process.env,
  ...ns,
  JOBS_SCHEMA: `jobs_${ns.DATABASE_SCHEMA}`,
  JOB_EXPIRE_SECONDS: '20',
  JOB_RETRY_LIMIT: '10',
  JOB_MAINTENANCE_SECONDS: '1',
};
// Small on purpose (the first 2 s, 15 fps): the subject is the queue, not the solver.
const recipe = { scale: [1.1, 0.9], end: 240, lv0: 3, lv1: 2, fps: 15 };
const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-batch-test-'));
const recipeFile = path.join(tmp, 'recipe.json');
fs.writeFileSync(recipeFile, JSON.stringify(recipe));
const workers = [];
after(() => {
  for (const w of workers) if (w.exitCode === null && w.signalCode === null) w.kill('SIGKILL');
  fs.rmSync(tmp, { recursive: true, force: true });
});

const cli = (args) => spawnSync(process.execPath, [duet, ...args], { env, encoding: 'utf8', timeout: 120_000 });

function startWorker() {
  const child = spawn(process.execPath, [duet, 'worker'], { env, stdio: ['ignore', 'pipe', 'pipe'] });
  child.out = '';
  child.stdout.on('data', (d) => (child.out += d));
  child.stderr.on('data', (d) => (child.out += d));
  workers.push(child);
  return child;
}

async function until(what, fn, timeoutMs) {
  const t0 = Date.now();
  for (;;) {
    const v = await fn();
    if (v) return v;
    if (Date.now() - t0 > timeoutMs) throw new Error(`timed out waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 250));
  }
}

test('duet batch + two workers, one killed mid-job: one result per take, equal to duet retarget', async () => {
  assert.ok(fs.existsSync(native), `${native} is missing: node scripts/build.mjs --only=spade-host,native`);
  const takes = cmuTakes();
  assert.ok(takes.length >= 3, `CMU pairs in ${cmuDir}`);
  const queued = cli(['batch', cmuDir, '--recipe', recipeFile, '--name', 'cmu']);
  assert.equal(queued.status, 0, queued.stderr);
  assert.match(queued.stdout, new RegExp(`queued ${takes.length} take`));
  const again = cli(['batch', cmuDir, '--recipe', recipeFile, '--name', 'cmu']);
  assert.match(again.stdout, /queued 0 take\(s\), \d+ already in the batch/, 'enqueuing twice adds nothing');

  const a = startWorker();
  const b = startWorker();
  const victimTake = await until('a job on worker A', () => /cmu\/(\S+) started/.exec(a.out)?.[1], 60_000);
  a.kill('SIGKILL'); // mid-job: its duet retarget is running
  await new Promise((r) => a.once('exit', r));

  const status = await until(
    'every take done',
    () => {
      const s = cli(['batch', '--status', '--name', 'cmu']);
      return new RegExp(`${takes.length} done`).test(s.stdout) && s.stdout;
    },
    240_000,
  );
  for (const t of takes) {
    assert.match(status, new RegExp(`${path.basename(t[0]).split('_')[1].replace('.bvh', '')}\\tdone`));
  }
  assert.match(b.out, new RegExp(`cmu/${victimTake} started`), 'the killed job was retried by the other worker');

  const results = await openResults(settingsFromEnv(env));
  try {
    const rows = await results.results('cmu');
    assert.equal(rows.length, takes.length, 'exactly one result per take');
    assert.equal(new Set(rows.map((r) => r.take)).size, takes.length);
    for (const row of rows) {
      const files = takes.find((t) => path.basename(t[0]).includes(`_${row.take}.`));
      const ref = path.join(tmp, `ref-${row.take}`);
      const r = spawnSync(process.execPath, [duet, 'retarget', ...files, ...recipeArgs(recipe), '--out', ref], {
        encoding: 'utf8',
      });
      assert.equal(r.status, 0, r.stderr);
      const stored = JSON.parse(row.files);
      const refNames = fs
        .readdirSync(ref)
        .filter((n) => n.endsWith('.bvh'))
        .sort();
      assert.deepEqual(Object.keys(stored).sort(), refNames, `take ${row.take}: the same files`);
      for (const n of refNames) {
        assert.ok(
          (await results.read(stored[n])).equals(fs.readFileSync(path.join(ref, n))),
          `take ${row.take}: ${n} differs from duet retarget's`,
        );
      }
    }
  } finally {
    await results.close();
  }
});

// duet batch without DATABASE_URL: the same jobs on a local pool of processes, one folder of
// results per take, each identical to `duet retarget`'s for the same settings; a second run
// skips the takes already done; --status lists them.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawnSync } from 'node:child_process';
import { cmuDir, cmuTakes, repoRoot } from '../data-dir.js';
import { recipeArgs } from '../../bin/batch/takes.js';

const duet = path.join(repoRoot, 'bin/duet.js');
const env = { ...process.env };
delete env.DATABASE_URL; // the local pool, whatever the caller's environment
const cli = (args) => spawnSync(process.execPath, [duet, ...args], { encoding: 'utf8', env });
// Small on purpose (the first 2 s, 15 fps): the subject is the batch, not the solver.
const recipe = { scale: [1.1, 0.9], end: 240, lv0: 3, lv1: 2, fps: 15 };

test('duet batch on a local pool: one result per take, identical to duet retarget', () => {
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-batch-local-'));
  try {
    const recipeFile = path.join(tmp, 'recipe.json');
    fs.writeFileSync(recipeFile, JSON.stringify(recipe));
    const out = path.join(tmp, 'out');
    const r = cli(['batch', cmuDir, '--recipe', recipeFile, '--out', out, '--jobs', '2']);
    assert.equal(r.status, 0, r.stderr + r.stdout);
    const takes = cmuTakes();
    const names = takes.map(([a]) => /_(\d+)\.bvh$/.exec(a)[1]).sort();
    assert.deepEqual(fs.readdirSync(out).sort(), names);
    for (const [i, files] of takes.entries()) {
      const take = /_(\d+)\.bvh$/.exec(files[0])[1];
      const ref = path.join(tmp, `ref-${i}`);
      const rr = cli(['retarget', ...files, ...recipeArgs(recipe), '--out', ref]);
      assert.equal(rr.status, 0, rr.stderr);
      const bvhs = fs
        .readdirSync(ref)
        .filter((n) => n.endsWith('.bvh'))
        .sort();
      assert.deepEqual(
        fs
          .readdirSync(path.join(out, take))
          .filter((n) => n.endsWith('.bvh'))
          .sort(),
        bvhs,
      );
      for (const n of bvhs) {
        assert.ok(fs.readFileSync(path.join(out, take, n)).equals(fs.readFileSync(path.join(ref, n))), `${take}/${n}`);
      }
      const report = JSON.parse(fs.readFileSync(path.join(out, take, 'report.json'), 'utf8'));
      assert.equal(report.engine, 'native');
    }
    const again = cli(['batch', cmuDir, '--recipe', recipeFile, '--out', out, '--jobs', '2']);
    assert.equal(again.status, 0);
    assert.equal(again.stdout.trim(), '', 'a second run finds every take done');
    const status = cli(['batch', '--status', '--out', out]);
    assert.equal(status.stdout.trim().split('\n').length, takes.length);
    assert.ok(
      status.stdout
        .trim()
        .split('\n')
        .every((l) => /\tdone$/.test(l)),
      status.stdout,
    );
  } finally {
    fs.rmSync(tmp, { recursive: true, force: true });
  }
});

test('duet batch refuses an unknown recipe setting before running anything', () => {
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-batch-bad-'));
  try {
    fs.writeFileSync(path.join(tmp, 'r.json'), JSON.stringify({ scale: [1, 1], wobble: 3 }));
    const r = cli(['batch', cmuDir, '--recipe', path.join(tmp, 'r.json'), '--out', path.join(tmp, 'o')]);
    assert.equal(r.status, 1);
    assert.match(r.stderr, /unknown setting "wobble"/);
    assert.equal(fs.existsSync(path.join(tmp, 'o')), false);
  } finally {
    fs.rmSync(tmp, { recursive: true, force: true });
  }
});

// Tests for scripts/make-demo.mjs: the synthetic demo's bytes, the CMU pair shipped with its
// acknowledgement, a missing CMU folder.
// Run: node --test core/test/demo-script.test.js

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { DEMO_CREDIT, DEMO_PAIR } from '../demo/demo-defaults.js';
import { parseBVH, writeBVH } from '../formats/bvh.js';

import { repo, lead } from './demo-fixture.js';

test('scripts/make-demo.mjs --synthetic writes the same bytes every run', () => {
  const dirs = [mkdtempSync(join(tmpdir(), 'duet-demo-')), mkdtempSync(join(tmpdir(), 'duet-demo-'))];
  try {
    for (const d of dirs) {
      execFileSync(process.execPath, [join(repo, 'scripts', 'make-demo.mjs'), '--synthetic', d], { stdio: 'pipe' });
    }
    const manifest = JSON.parse(readFileSync(join(dirs[0], 'scene.json'), 'utf8'));
    assert.equal(manifest.fps, 30);
    assert.deepEqual(manifest.files, ['demo-lead.bvh', 'demo-follow.bvh']);
    assert.match(manifest.name, /^Demo: /);
    for (const f of [...manifest.files, 'scene.json']) {
      assert.ok(readFileSync(join(dirs[0], f)).equals(readFileSync(join(dirs[1], f))), `${f} differs between runs`);
    }
    const back = parseBVH(readFileSync(join(dirs[0], 'demo-lead.bvh'), 'utf8'), { file: 'demo-lead.bvh' });
    assert.equal(back.frameCount, 240);
    assert.equal(readFileSync(join(dirs[0], 'demo-lead.bvh'), 'utf8'), writeBVH(lead));
  } finally {
    for (const d of dirs) rmSync(d, { recursive: true, force: true });
  }
});

test("scripts/make-demo.mjs ships the CMU pair unchanged, with CMU's acknowledgement", () => {
  const dir = mkdtempSync(join(tmpdir(), 'duet-demo-'));
  const dataDir = process.env.DUET_DATA_DIR || resolve(repo, '../shared/data/cmu');
  try {
    execFileSync(process.execPath, [join(repo, 'scripts', 'make-demo.mjs'), dir], { stdio: 'pipe' });
    const manifest = JSON.parse(readFileSync(join(dir, 'scene.json'), 'utf8'));
    assert.deepEqual(manifest.files, DEMO_PAIR.files);
    assert.deepEqual(manifest.characters, DEMO_PAIR.characters);
    for (const f of manifest.files)
      assert.ok(readFileSync(join(dir, f)).equals(readFileSync(join(dataDir, f))), `${f} as in the CMU folder`);
    const readme = readFileSync(join(dir, 'README.txt'), 'utf8');
    assert.match(readme, /obtained from mocap\.cs\.cmu\.edu/);
    assert.match(readme, /NSF EIA-0196217/);
    assert.match(
      readFileSync(join(dataDir, 'README.txt'), 'utf8'),
      new RegExp(DEMO_CREDIT.acknowledgement.slice(0, 40).replace(/\./g, '\\.')),
      "the acknowledgement is CMU's words",
    );
    // a re-run overwrites
    execFileSync(process.execPath, [join(repo, 'scripts', 'make-demo.mjs'), dir], { stdio: 'pipe' });
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

test('scripts/make-demo.mjs without the CMU folder says where it looked and fails', () => {
  const dir = mkdtempSync(join(tmpdir(), 'duet-demo-'));
  try {
    assert.throws(
      () =>
        execFileSync(process.execPath, [join(repo, 'scripts', 'make-demo.mjs'), dir], {
          stdio: 'pipe',
          env: { ...process.env, DUET_DATA_DIR: join(dir, 'nowhere') },
        }),
      (e) => /22_17\.bvh, 23_17\.bvh not found in .*nowhere/.test(String(e.stderr)),
    );
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});

// The frame limit is a deployment setting (core/formats/limits.js FRAME_LIMIT: MAX_FRAMES, default
// 500,000 frames, which admits a 10-minute take at 120 fps): a clip over it is refused by every
// reader with a message naming the limit and the setting; the CLI reads the setting from its
// environment and says the same.
import test from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { FRAME_LIMIT, LIMITS, frameLimitFromEnv } from '../formats/limits.js';
import { readClipFile } from '../formats/read-clip.js';
import { FormatError } from '../formats/errors.js';

const REPO = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const HEAD = 'HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 2 Xposition Yrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n';
const clip = (frames) => HEAD + `MOTION\nFrames: ${frames}\nFrame Time: 0.0083333\n` + '1 2\n'.repeat(frames);
const bytes = (text) => new TextEncoder().encode(text);

test('the default admits a 10-minute take at 120 fps, and the setting is MAX_FRAMES', () => {
  assert.equal(FRAME_LIMIT.env, 'MAX_FRAMES');
  assert.equal(LIMITS.maxFrames, FRAME_LIMIT.default);
  assert.ok(FRAME_LIMIT.default >= 10 * 60 * 120, `${FRAME_LIMIT.default} frames`);
  assert.equal(frameLimitFromEnv({}), FRAME_LIMIT.default);
  assert.equal(frameLimitFromEnv({ MAX_FRAMES: '' }), FRAME_LIMIT.default);
  assert.equal(frameLimitFromEnv({ MAX_FRAMES: '72000' }), 72000);
  for (const bad of ['abc', '0', '-5', '1.5']) {
    assert.throws(() => frameLimitFromEnv({ MAX_FRAMES: bad }), /MAX_FRAMES must be a whole number of frames/);
  }
});

test('a clip over maxFrames is refused naming the limit and the setting; one at it opens', async () => {
  const scene = await readClipFile(bytes(clip(50)), 'ok.bvh', { maxFrames: 50 });
  assert.equal(scene.characters[0].frameCount, 50);
  await assert.rejects(readClipFile(bytes(clip(51)), 'long.bvh', { maxFrames: 50 }), (e) => {
    assert.ok(e instanceof FormatError, e?.name);
    assert.equal(e.file, 'long.bvh');
    assert.match(e.message, /has 51 frames, more than the limit of 50 frames \(the MAX_FRAMES setting\)/);
    return true;
  });
  // the check on a read character (every format, FBX included) says the same
  const { checkCharacter } = await import('../formats/limits.js');
  const ch = (await readClipFile(bytes(clip(51)), 'long.bvh')).characters[0];
  assert.throws(
    () => checkCharacter(ch, 'long.bvh', { maxFrames: 50 }),
    /limit of 50 frames \(the MAX_FRAMES setting\)/,
  );
});

test('the CLI reads MAX_FRAMES from its environment and names it when a take is over it', () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-frames-'));
  try {
    const file = path.join(dir, 'take.bvh');
    fs.writeFileSync(file, clip(120));
    const duet = path.join(REPO, 'bin/duet.js');
    const env = (v) => ({ ...process.env, MAX_FRAMES: v });
    const ok = execFileSync(process.execPath, [duet, 'info', file], { env: env('120'), encoding: 'utf8' });
    assert.match(ok, /120/);
    const r = spawnSync(process.execPath, [duet, 'info', file], { env: env('100'), encoding: 'utf8' });
    assert.notEqual(r.status, 0);
    assert.match(r.stderr, /take\.bvh.*has 120 frames, more than the limit of 100 frames \(the MAX_FRAMES setting\)/);
    const bad = spawnSync(process.execPath, [duet, 'info', file], { env: env('lots'), encoding: 'utf8' });
    assert.notEqual(bad.status, 0);
    assert.match(bad.stderr, /MAX_FRAMES must be a whole number of frames/);
  } finally {
    fs.rmSync(dir, { recursive: true, force: true });
  }
});

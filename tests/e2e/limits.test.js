// End-to-end: a deployment's frame limit (issue 14). The server runs with MAX_FRAMES=5000; the
// editor asks it (GET /api/limits) and refuses a 60 s take at 120 fps (7201 frames with its T-pose line, made by
// scripts/make-long-take.mjs) in the message bar, naming the limit and the setting, and keeps
// the scene it had.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { REPO_ROOT } from './helpers/server.js';
import { openEditor, closeEditor } from './helpers/editor.js';

let editor, page, dir, files;

before(async () => {
  dir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-limits-e2e-'));
  execFileSync(
    process.execPath,
    [path.join(REPO_ROOT, 'scripts/make-long-take.mjs'), '--seconds', '60', '--out', dir],
    {
      stdio: 'ignore',
    },
  );
  files = ['22', '23'].map((s) => path.join(dir, `long-60s-${s}.bvh`));
  editor = await openEditor({ env: { MAX_FRAMES: '5000' } });
  ({ page } = editor);
});

after(async () => {
  await closeEditor(editor);
  if (dir) fs.rmSync(dir, { recursive: true, force: true });
});

test(
  'a take over MAX_FRAMES is refused in the editor, naming the limit and the setting',
  { timeout: 120_000 },
  async () => {
    const title = await page.locator('.scene-title').innerText();
    await page.getByLabel('Open clips').setInputFiles(files);
    const msg = page.getByTestId('message');
    await msg.waitFor({ timeout: 60_000 });
    const text = await msg.innerText();
    assert.match(text, /long-60s-22\.bvh: This take has more frames than this Duet is set to accept/);
    assert.match(text, /has 7201 frames, more than the limit of 5000 frames \(the MAX_FRAMES setting\)/);
    assert.equal(await page.locator('.scene-title').innerText(), title, 'the scene it had stays');
  },
);

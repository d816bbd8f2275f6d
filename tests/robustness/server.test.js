// A seeded sample of the robustness corpus (scripts/make-robustness-corpus.mjs) uploaded to the
// app as the product builds it: buildApp without readClipFile, so every upload is read in the
// real reader processes of server/parse-pool.js with their time and memory limits. Each case
// ends in a 201 whose clips have finite fps and frames, or a 4xx in the { error, detail } shape
// naming the file; never a 5xx, never a hang (CASE_MS), and /api/health answers 200 after it.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { makeCorpus, rng } from '../../scripts/make-robustness-corpus.mjs';
import { buildApp } from '../../server/app.js';
import { cmuDir, repoRoot } from '../data-dir.js';

const SEED = Number(process.env.DUET_CORPUS_SEED || 1);
const SAMPLE = Number(process.env.DUET_SERVER_CORPUS_CASES || 40);
const CASE_MS = 20_000;
const corpus = makeCorpus(path.join(os.tmpdir(), `duet-robustness-server-${process.pid}`), { seed: SEED });

// Every kind of defect in the sample, not 40 bit flips: the cases are grouped by kind (hand-made,
// cut, flip, number, line, and BVH or FBX), then drawn round-robin from the shuffled groups.
function kindOf(c) {
  if (c.from === 'hand') return c.file.startsWith('deep-') ? 'deep' : 'hand';
  return `${path.extname(c.file)}-${c.how.split('-')[0]}`;
}
function sample(cases, n, seed) {
  const rand = rng(seed * 7919);
  const groups = new Map();
  for (const c of cases) {
    const k = kindOf(c);
    if (!groups.has(k)) groups.set(k, []);
    groups.get(k).push(c);
  }
  for (const g of groups.values()) {
    for (let i = g.length - 1; i > 0; i--) {
      const j = Math.floor(rand() * (i + 1));
      [g[i], g[j]] = [g[j], g[i]];
    }
  }
  const out = [];
  const lists = [...groups.values()];
  for (let round = 0; out.length < n && lists.some((g) => g.length > round); round++) {
    for (const g of lists) if (g[round] && out.length < n) out.push(g[round]);
  }
  return out;
}

const picked = sample(corpus.cases, SAMPLE, SEED);
let server;

test.before(async () => {
  // The per-client upload limits are not the subject; the reader limits are the product's defaults.
  // As server/test/helpers.js startApp does for the embedded store (not imported: its store
  // helpers load the S3 client, which this suite does not need).
  const dataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-robustness-server-data-'));
  const app = await buildApp({ dataDir, logger: false, writeRateLimitMax: 0, maxUploadsPerClient: 0 });
  await app.listen({ port: 0, host: '127.0.0.1' });
  server = { app, dataDir, url: `http://127.0.0.1:${app.server.address().port}` };
});
test.after(async () => {
  await server?.app.close();
  if (server) fs.rmSync(server.dataDir, { recursive: true, force: true });
  fs.rmSync(corpus.dir, { recursive: true, force: true });
});

test('the sample mixes the kinds of defect', () => {
  const kinds = new Set(picked.map(kindOf));
  assert.equal(picked.length, Math.min(SAMPLE, corpus.cases.length));
  for (const k of ['hand', 'deep', '.bvh-cut', '.bvh-flip', '.bvh-number', '.bvh-line', '.fbx-cut', '.fbx-flip']) {
    assert.ok(kinds.has(k), `no ${k} case among ${[...kinds].join(', ')}`);
  }
});

async function post(c, signal, bytes = fs.readFileSync(path.join(corpus.dir, c.file))) {
  const form = new FormData();
  form.append('file', new Blob([bytes]), c.file);
  const res = await fetch(`${server.url}/api/clips`, { method: 'POST', body: form, signal });
  const text = await res.text();
  let body = null;
  try {
    body = JSON.parse(text);
  } catch {
    /* asserted below: every answer is JSON */
  }
  return { status: res.status, body, text };
}

// The unmutated sources must be accepted: otherwise a sample refused whole (seed 1's is) would
// pass against a server that refuses everything, and the 201 checks below would never run.
for (const [file, dir] of [
  ['18_01.bvh', cmuDir],
  ['two-bone-ascii.fbx', 'tests/fixtures/fbx'],
]) {
  test(`the unmutated ${file} is accepted with finite metadata`, async () => {
    const r = await post({ file }, AbortSignal.timeout(CASE_MS), fs.readFileSync(path.resolve(repoRoot, dir, file)));
    assert.equal(r.status, 201, r.text.slice(0, 300));
    const [clip] = r.body.clips;
    assert.ok(Number.isFinite(clip.fps) && clip.fps > 0, `fps ${clip.fps}`);
    assert.ok(Number.isInteger(clip.frames) && clip.frames > 1, `frames ${clip.frames}`);
  });
}

for (const c of picked) {
  test(`${c.file} (${c.from}, ${c.how}; seed ${SEED}): 201 or a 4xx naming it, then health`, async (t) => {
    const t0 = performance.now();
    let r;
    try {
      r = await post(c, AbortSignal.timeout(CASE_MS));
    } catch (err) {
      assert.fail(`no answer in ${CASE_MS} ms (${err.name}: ${err.message})`);
    }
    const ms = performance.now() - t0;
    t.diagnostic(`${r.status} ${r.body?.error ?? ''} in ${ms.toFixed(0)} ms`);
    assert.ok(r.body, `the answer (${r.status}) is JSON: ${r.text.slice(0, 200)}`);
    assert.ok(r.status < 500, `a server error ${r.status}: ${r.text.slice(0, 300)}`);
    if (r.status === 201) {
      assert.equal(c.expect, 'any', `accepted a file that must be refused (${c.reason})`);
      assert.equal(r.body.clips.length, 1);
      const clip = r.body.clips[0];
      assert.ok(Number.isFinite(clip.fps) && clip.fps > 0, `fps ${clip.fps}`);
      assert.ok(Number.isInteger(clip.frames) && clip.frames > 0, `frames ${clip.frames}`);
      assert.ok(Number.isInteger(clip.joints) && clip.joints > 0, `joints ${clip.joints}`);
    } else {
      assert.ok(r.status >= 400 && r.status < 500, `status ${r.status}`);
      assert.equal(typeof r.body.error, 'string', r.text);
      assert.equal(typeof r.body.detail, 'string', r.text);
      assert.ok(r.body.detail.includes(c.file), `the detail names ${c.file}: ${r.body.detail}`);
      if (c.reason) assert.match(r.body.detail, new RegExp(c.reason));
    }
    const health = await fetch(`${server.url}/api/health`, { signal: AbortSignal.timeout(5000) });
    assert.equal(health.status, 200, `health after the case: ${await health.text()}`);
    await health.arrayBuffer().catch(() => {});
    assert.ok(ms < CASE_MS, `${ms.toFixed(0)} ms`);
  });
}

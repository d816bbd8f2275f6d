// The generated robustness corpus (scripts/make-robustness-corpus.mjs) through the reader the
// browser, the CLI and the server share: every case ends in a FormatError that names the file
// and a reason, or in a valid scene (finite, bounded values and world positions); never a
// crash, a hang (CASE_MS a case) or a memory blow-up (WORKER_MB a worker). Two workers.
import test from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { Worker } from 'node:worker_threads';
import { makeCorpus } from '../../scripts/make-robustness-corpus.mjs';

const SEED = Number(process.env.DUET_CORPUS_SEED || 1);
const CASE_MS = 20000;
const WORKER_MB = 1024;
const corpus = makeCorpus(path.join(os.tmpdir(), `duet-robustness-${process.pid}`), { seed: SEED });

class Reader {
  start() {
    this.worker = new Worker(new URL('./read-worker.js', import.meta.url), {
      resourceLimits: { maxOldGenerationSizeMb: WORKER_MB },
    });
    this.worker.unref();
  }
  read(file) {
    if (!this.worker) this.start();
    const w = this.worker;
    return new Promise((resolve) => {
      const done = (r) => {
        clearTimeout(timer);
        w.off('message', done);
        w.off('error', crash);
        w.off('exit', crash);
        resolve(r);
      };
      const crash = (e) => {
        this.worker = null;
        done({ kind: 'crash', message: String(e?.message ?? `worker exited ${e}`) });
      };
      const timer = setTimeout(() => {
        this.worker = null;
        w.terminate();
        done({ kind: 'hang' });
      }, CASE_MS);
      w.on('message', done);
      w.once('error', crash);
      w.once('exit', crash);
      w.postMessage({ path: path.join(corpus.dir, file), name: file });
    });
  }
  stop() {
    if (this.worker) this.worker.terminate();
  }
}

const readers = [new Reader(), new Reader()];
// cases are read ahead, two at a time, and each test awaits its own result
let next = 0;
const results = corpus.cases.map(() => null);
const pending = corpus.cases.map(() => {
  let resolve;
  const p = new Promise((res) => {
    resolve = res;
  });
  p.resolve = resolve;
  return p;
});
async function pump(reader) {
  while (next < corpus.cases.length) {
    const i = next++;
    const t0 = performance.now();
    results[i] = await reader.read(corpus.cases[i].file);
    results[i].ms = performance.now() - t0;
    pending[i].resolve(results[i]);
  }
  reader.stop();
}
readers.forEach(pump);

for (const [i, c] of corpus.cases.entries()) {
  test(`${c.file} (${c.from}, ${c.how}; seed ${SEED}): a clear error or a valid scene`, async () => {
    const r = await pending[i];
    assert.notEqual(r.kind, 'hang', `no answer in ${CASE_MS} ms`);
    assert.notEqual(r.kind, 'crash', `the reader crashed its worker: ${r.message}`);
    if (r.kind === 'ok') {
      assert.equal(c.expect, 'any', `accepted a file that must be refused (${c.reason})`);
      assert.equal(r.problem, null, `the scene read holds ${r.problem}`);
      return;
    }
    assert.ok(r.formatError, `a FormatError, got ${r.name}: ${r.message}`);
    assert.equal(r.file, c.file, `the error names the file: ${r.message}`);
    assert.ok(r.message.startsWith(`${c.file}`), r.message);
    assert.ok(r.reason && r.reason.length > 5, `a reason: ${r.message}`);
    assert.doesNotMatch(r.message, /\n\s+at /, 'no stack trace in the message');
    if (c.reason) assert.match(r.message, new RegExp(c.reason));
  });
}

test('the corpus is the size it says, and every case answered', async () => {
  await Promise.all(pending);
  assert.ok(corpus.cases.length >= 120, `${corpus.cases.length} cases`);
  const accepted = results.filter((r) => r.kind === 'ok').length;
  // mutants that still read must exist (bit flips in numbers): the check above then ran on them
  assert.ok(accepted >= 5, `${accepted} cases read as valid scenes`);
  const slowest = results.reduce((a, r, i) => (r.ms > a.ms ? { ms: r.ms, file: corpus.cases[i].file } : a), { ms: 0 });
  console.log(
    `${corpus.cases.length} cases, ${accepted} valid scenes, slowest ${slowest.file} ` + `${slowest.ms.toFixed(0)} ms`,
  );
});

test.after(() => fs.rmSync(corpus.dir, { recursive: true, force: true }));

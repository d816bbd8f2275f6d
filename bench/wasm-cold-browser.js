// chromiumStages(bytes, settingsText, { wasmDir, profileDir }): bench/cold-stages.js in a module worker
// (bench/cold-stages-worker.js) of a freshly launched headless Chromium, on the WASM files that
// bench/solver-page.js serves. Without profileDir nothing is compiled before (what a first visit
// pays); with it, the browser keeps its profile, and with it its wasm code cache, between calls.
// Returns what coldAndWarmStages returns, and loadMs.
// chromiumVisits(bytes, settingsText, { wasmDir, visits, args }): a first visit and returning ones in
// one new profile (args: more Chromium switches): [{ ...stages, codeCacheKB }] per visit.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { withSolverPage } from './solver-page.js';

const PAGE_JS = `
window.stages = (settings) => new Promise((resolve) => {
  const worker = new Worker('/bench/cold-stages-worker.js', { type: 'module' });
  window.endStages = () => worker.terminate();
  worker.onmessage = (e) => resolve(e.data);
  worker.onerror = (e) => resolve({ error: e.message || 'worker error' });
  worker.postMessage({ settings });
});
window.pageReady = true;
`;
// V8 hands a module's optimised code to Chromium's cache once 1 MB of it has been compiled, or once
// no function has tiered up for 2 s; a worker must still run then. The second check, as V8 ships it,
// comes seconds where it means milliseconds (BENCHMARKS.md, "Why Chromium does not cache duet.wasm"),
// so a visit this short is cached only with V8's caching delay off (the args of the second series).
const CACHE_WRITE_MS = 3000;

export async function chromiumStages(bytes, settings, { wasmDir, profileDir, args } = {}) {
  const run = async (page) => {
    const t = await page.evaluate((s) => window.stages(s), settings);
    if (profileDir) await page.waitForTimeout(CACHE_WRITE_MS);
    await page.evaluate(() => window.endStages());
    if (t.error) throw new Error(t.error);
    return t;
  };
  return withSolverPage(bytes, PAGE_JS, run, { wasmDir, profileDir, args });
}

/** Bytes under dir (0 if it does not exist). */
function folderBytes(dir) {
  if (!fs.existsSync(dir)) return 0;
  return fs
    .readdirSync(dir, { withFileTypes: true, recursive: true })
    .filter((e) => e.isFile())
    .reduce((sum, e) => sum + fs.statSync(path.join(e.parentPath ?? e.path, e.name)).size, 0);
}

export async function chromiumVisits(bytes, settings, { wasmDir, visits = 3, args } = {}) {
  const profileDir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-chromium-profile-'));
  try {
    const out = [];
    for (let v = 0; v < visits; v++) {
      const t = await chromiumStages(bytes, settings, { wasmDir, profileDir, args });
      out.push({ ...t, codeCacheKB: folderBytes(path.join(profileDir, 'Default', 'Code Cache', 'wasm')) / 1024 });
    }
    return out;
  } finally {
    fs.rmSync(profileDir, { recursive: true, force: true });
  }
}

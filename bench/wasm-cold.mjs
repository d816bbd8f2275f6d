// node bench/wasm-cold.mjs <scene.bin> <settings.txt> [threads]: one solve in this fresh process (what a
// user's first solve pays: module compilation, the first tier of the JIT, the pthread pool
// started), printed as one JSON line { loadMs, preprocessMs, lv0Ms, lv1Ms, totalMs }. Started by
// bench/wasm.mjs for its cold per-stage table.
import fs from 'node:fs';
import { createWasmSolver } from '../core/solver/wasm-engine.js';
import { disposeDuetModule, loadDuetModule } from '../core/solver/wasm-module.js';

const [sceneFile, settingsFile, threads = '1'] = process.argv.slice(2);
const t0 = performance.now();
const module = await loadDuetModule({ poolSize: 2 });
const loadMs = performance.now() - t0;
const solver = createWasmSolver(module, new Uint8Array(fs.readFileSync(sceneFile)), {
  threads: Number(threads),
});
try {
  const { lv0Ms, lv1Ms, totalMs } = solver.run(fs.readFileSync(settingsFile, 'utf8')).report.timing;
  console.log(JSON.stringify({ loadMs, preprocessMs: solver.preprocessMs, lv0Ms, lv1Ms, totalMs }));
} finally {
  solver.dispose();
  disposeDuetModule(module);
}

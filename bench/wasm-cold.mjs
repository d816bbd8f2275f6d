// node bench/wasm-cold.mjs <scene.bin> <settings.txt> [threads] [--after=demo.bin]: the per-stage
// times of bench/cold-stages.js in this fresh process, after the module is loaded (loadMs: its
// load). Prints one JSON line { loadMs, preprocessMs, lv0Ms, lv1Ms, totalMs, warm: { ... } }; with
// --after, { loadMs, preprocessMs, lv0Ms, lv1Ms, totalMs } of the scene's first solve after the demo's. The
// module is the one DUET_WASM_DIR names (default public/wasm). Started by bench/wasm.mjs for its
// per-stage table.
import fs from 'node:fs';
import { disposeDuetModule, loadDuetModule } from '../core/solver/wasm-module.js';
import { coldAndWarmStages, firstAfter } from './cold-stages.js';

const after = process.argv.find((a) => a.startsWith('--after='))?.slice('--after='.length);
const [sceneFile, settingsFile, threads = '1'] = process.argv.slice(2).filter((a) => !a.startsWith('--'));
const t0 = performance.now();
const module = await loadDuetModule({ poolSize: 2 });
const loadMs = performance.now() - t0;
const scene = new Uint8Array(fs.readFileSync(sceneFile));
const settings = fs.readFileSync(settingsFile, 'utf8');
try {
  const times = after
    ? firstAfter(module, new Uint8Array(fs.readFileSync(after)), scene, settings, Number(threads))
    : coldAndWarmStages(module, scene, settings, Number(threads));
  console.log(JSON.stringify({ loadMs, ...times }));
} finally {
  disposeDuetModule(module);
}

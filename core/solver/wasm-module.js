// Duet - loading the engine's WebAssembly module (public/wasm/duet.{js,wasm,worker.js},
// built by scripts/build.mjs from wasm/) and thin wrappers over its C API
// (wasm/src/api/duet_c_api.h). SPDX-License-Identifier: GPL-3.0-or-later
//
// Works in:
// - a browser Web Worker (classic or module): the Emscripten script (emcc 3.1.6, pthreads,
//   MODULARIZE, EXPORT_NAME=createDuetModule) is loaded with importScripts() in a classic
//   worker; in a module worker (where importScripts exists but throws) its ES-module copy
//   public/wasm/duet.mjs is import()ed (CSP-safe), and only if that fails the classic script is
//   fetched and evaluated with new Function (needs a CSP with 'unsafe-eval'). The pthread
//   workers load `mainScriptUrlOrBlob` (the absolute URL of duet.js) and `duet.worker.js`
//   next to it. WASM threads need a cross-origin-isolated page (COOP same-origin + COEP
//   require-corp), otherwise SharedArrayBuffer is missing and loading fails.
// - Node >= 20: duet.js is require()d (public/wasm/package.json marks the folder CommonJS,
//   since the repo is "type": "module") and the .wasm bytes are passed as `wasmBinary`
//   (Node 20's global fetch would make this emcc try to fetch a file path).
//
// The pthread pool is created at start-up with `poolSize` workers: by default the hardware
// threads (navigator.hardwareConcurrency / os.availableParallelism()), clamped to 1..16.
// Native code must not run more threads at once than module.duetPoolSize.
//
// API
//   loadDuetModule({ scriptUrl?, moduleUrl?, wasmUrl?, poolSize?, wasmBinary?, print?, printErr? })
//       -> Promise<Module>   (module.duetPoolSize, module.duetVersion are set)
//   interactionMeshEdges(module, positions: Float64Array (3n)) -> Uint32Array (2E: i<j pairs)
//   supportPolygon(module, xy: Float64Array (2n)) -> Float64Array (2h, CCW hull points)
//   duetThreads(module) -> number; duetVersion(module) -> string
//   disposeDuetModule(module)   terminates the pthread workers (lets Node exit)

const MAX_POOL = 16;

const isNode =
  typeof process === 'object' &&
  process !== null &&
  typeof process.versions === 'object' &&
  typeof process.versions.node === 'string' &&
  typeof window === 'undefined' &&
  typeof importScripts !== 'function' &&
  typeof WorkerGlobalScope === 'undefined';

function clampPool(n) {
  n = Math.floor(Number(n));
  if (!Number.isFinite(n) || n < 1) return 1;
  return Math.min(n, MAX_POOL);
}

async function loadInNode(opts) {
  // Variable specifiers keep bundlers (Vite) from trying to resolve Node built-ins.
  const nm = 'node:module',
    nf = 'node:fs',
    np = 'node:path',
    no = 'node:os',
    nu = 'node:url';
  const [{ createRequire }, fs, path, os, url] = await Promise.all([
    import(/* @vite-ignore */ nm),
    import(/* @vite-ignore */ nf),
    import(/* @vite-ignore */ np),
    import(/* @vite-ignore */ no),
    import(/* @vite-ignore */ nu),
  ]);
  const here = path.dirname(url.fileURLToPath(import.meta.url));
  const defaultDir = process.env.DUET_WASM_DIR || path.resolve(here, '../../public/wasm');
  const scriptPath = opts.scriptUrl
    ? String(opts.scriptUrl).startsWith('file:')
      ? url.fileURLToPath(opts.scriptUrl)
      : path.resolve(String(opts.scriptUrl))
    : path.join(defaultDir, 'duet.js');
  const dir = path.dirname(scriptPath);
  const wasmPath = opts.wasmUrl
    ? String(opts.wasmUrl).startsWith('file:')
      ? url.fileURLToPath(opts.wasmUrl)
      : path.resolve(String(opts.wasmUrl))
    : path.join(dir, 'duet.wasm');
  if (!fs.existsSync(scriptPath)) {
    throw new Error(`duet WASM module not found at ${scriptPath}: run node scripts/build.mjs`);
  }
  const require = createRequire(import.meta.url);
  const factory = require(scriptPath);
  const poolSize = clampPool(opts.poolSize ?? (os.availableParallelism ? os.availableParallelism() : os.cpus().length));
  const wasmBinary = opts.wasmBinary ?? fs.readFileSync(wasmPath);
  return {
    factory,
    poolSize,
    moduleArgs: {
      wasmBinary,
      locateFile: (p) => path.join(dir, p),
      mainScriptUrlOrBlob: scriptPath,
    },
  };
}

function defaultScriptUrl() {
  let base = '/';
  try {
    // Vite replaces import.meta.env.BASE_URL at build time; elsewhere it is undefined.
    base = (import.meta.env && import.meta.env.BASE_URL) || '/';
  } catch {
    /* not under Vite */
  }
  const origin = typeof self !== 'undefined' && self.location ? self.location.href : undefined;
  return new URL(`${base.replace(/\/?$/, '/')}wasm/duet.js`, origin).href;
}

async function loadInBrowser(opts) {
  const scriptUrl = new URL(opts.scriptUrl || defaultScriptUrl(), self.location.href).href;
  const wasmUrl = opts.wasmUrl ? new URL(opts.wasmUrl, self.location.href).href : null;
  if (
    typeof SharedArrayBuffer === 'undefined' ||
    (typeof crossOriginIsolated !== 'undefined' && !crossOriginIsolated)
  ) {
    throw new Error('WASM threads need a cross-origin-isolated page (COOP: same-origin, COEP: require-corp)');
  }
  let factory;
  let importError = null;
  if (typeof importScripts === 'function') {
    // Classic worker: importScripts works. A module worker has the function too, but it throws.
    try {
      importScripts(scriptUrl);
      factory = self.createDuetModule;
    } catch {
      factory = undefined;
    }
  }
  if (typeof factory !== 'function') {
    // Module worker: import the ES-module copy (duet.mjs, written by scripts/build.mjs).
    // CSP-safe ('self'), unlike evaluating the text.
    const mjsUrl = opts.moduleUrl
      ? new URL(opts.moduleUrl, self.location.href).href
      : scriptUrl.replace(/\.js($|\?)/, '.mjs$1');
    try {
      factory = (await import(/* @vite-ignore */ mjsUrl)).default;
    } catch (e) {
      importError = e;
    }
  }
  if (typeof factory !== 'function') {
    // Last resort (e.g. a dev server that refuses to serve public/ files as modules): fetch
    // and evaluate the classic script; needs a CSP that allows it.
    const res = await fetch(scriptUrl);
    if (!res.ok) throw new Error(`cannot load ${scriptUrl}: HTTP ${res.status}`);
    const text = await res.text();
    // Emscripten tells a worker by typeof importScripts == 'function' (it never calls it in
    // the main module); give it a binding in case the global one is missing.
    const shim =
      typeof importScripts === 'function'
        ? importScripts
        : function importScripts() {
            throw new Error('importScripts is not available here');
          };
    try {
      factory = new Function('importScripts', `${text}\n;return createDuetModule;`)(shim);
    } catch (e) {
      throw new Error(`cannot load the WASM module script: ${importError ? importError.message : ''} / ${e.message}`, {
        cause: e,
      });
    }
  }
  if (typeof factory !== 'function') throw new Error(`${scriptUrl} did not define createDuetModule`);
  const hw = (typeof navigator !== 'undefined' && navigator.hardwareConcurrency) || 4;
  const poolSize = clampPool(opts.poolSize ?? hw);
  return {
    factory,
    poolSize,
    moduleArgs: {
      locateFile: (p) => (wasmUrl && p.endsWith('.wasm') ? wasmUrl : new URL(p, scriptUrl).href),
      mainScriptUrlOrBlob: scriptUrl,
      ...(opts.wasmBinary ? { wasmBinary: opts.wasmBinary } : {}),
    },
  };
}

export async function loadDuetModule(opts = {}) {
  const { factory, poolSize, moduleArgs } = isNode ? await loadInNode(opts) : await loadInBrowser(opts);
  const args = {
    ...moduleArgs,
    duetPoolSize: poolSize,
    print: opts.print || ((s) => console.log(s)),
    printErr: opts.printErr || ((s) => console.warn(s)),
  };
  const module = await factory(args);
  module.duetPoolSize = poolSize;
  module.duetVersion = module.UTF8ToString(module._duet_version());
  return module;
}

// Per-module scratch buffers in the WASM heap, grown on demand.
const scratch = new WeakMap();
function buffer(module, slot, bytes) {
  let s = scratch.get(module);
  if (!s) {
    s = {};
    scratch.set(module, s);
  }
  const b = s[slot];
  if (b && b.bytes >= bytes) return b.ptr;
  if (b) module._free(b.ptr);
  const size = Math.max(bytes, 1024);
  const ptr = module._malloc(size);
  if (!ptr) throw new Error('duet: out of WASM memory');
  s[slot] = { ptr, bytes: size };
  return ptr;
}

function copyIn(module, slot, array) {
  const ptr = buffer(module, slot, array.length * 8);
  module.HEAPF64.set(array, ptr >> 3);
  return ptr;
}

export function interactionMeshEdges(module, positions) {
  if (!(positions instanceof Float64Array)) positions = Float64Array.from(positions);
  if (positions.length % 3 !== 0) throw new Error('interactionMeshEdges: positions.length must be a multiple of 3');
  const n = positions.length / 3;
  const xyz = copyIn(module, 'in', positions);
  let maxEdges = Math.max(16, 8 * n);
  for (let attempt = 0; attempt < 2; attempt++) {
    const out = buffer(module, 'out', maxEdges * 8);
    const r = module._duet_interaction_mesh_edges(xyz, n, out, maxEdges);
    if (r >= 0) return new Uint32Array(module.HEAPU32.buffer, out, 2 * r).slice();
    if (r === -1) throw new Error('interactionMeshEdges: invalid input (non-finite coordinates?)');
    maxEdges = -r;
  }
  throw new Error('interactionMeshEdges: edge buffer sizing failed');
}

export function supportPolygon(module, xy) {
  if (!(xy instanceof Float64Array)) xy = Float64Array.from(xy);
  if (xy.length % 2 !== 0) throw new Error('supportPolygon: xy.length must be even');
  const n = xy.length / 2;
  const inp = copyIn(module, 'in2', xy);
  const out = buffer(module, 'out2', Math.max(1, n) * 16);
  const h = module._duet_support_polygon(inp, n, out, n);
  if (h < 0) throw new Error('supportPolygon: invalid input');
  return new Float64Array(module.HEAPF64.buffer, out, 2 * h).slice();
}

export function duetThreads(module) {
  return module._duet_threads();
}

export function duetVersion(module) {
  return module.UTF8ToString(module._duet_version());
}

export function disposeDuetModule(module) {
  const s = scratch.get(module);
  if (s) {
    for (const b of Object.values(s)) module._free(b.ptr);
    scratch.delete(module);
  }
  if (module.PThread && typeof module.PThread.terminateAllThreads === 'function') {
    module.PThread.terminateAllThreads();
  }
}

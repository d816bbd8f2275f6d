// Vite config for the Duet front end. Run from the repository root:
//   npx vite --config web/vite.config.js            (dev server)
//   npx vite build --config web/vite.config.js      (-> build/web)
//   npx vite preview --config web/vite.config.js    (serve build/web)
import { existsSync, readFileSync, readdirSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { defineConfig } from 'vite';
import react from '@vitejs/plugin-react';

const webDir = path.dirname(fileURLToPath(import.meta.url));
const publicDir = path.resolve(webDir, '../public');

// WASM threads need SharedArrayBuffer, which needs cross-origin isolation.
const isolationHeaders = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

// Development only: until public/demo/ exists, DUET_DEV_BVH="a.bvh,b.bvh" (absolute paths)
// serves those files as the demo scene, so the page can be worked on without the demo
// script. Nothing is copied into the repository and the production build ignores this.
function devDemoFallback() {
  const list = (process.env.DUET_DEV_BVH || '')
    .split(',')
    .map((s) => s.trim())
    .filter(Boolean);
  const files = list.flatMap((p) =>
    existsSync(p) && !p.endsWith('.bvh')
      ? readdirSync(p)
          .filter((f) => f.endsWith('.bvh'))
          .slice(0, 2)
          .map((f) => path.join(p, f))
      : [p],
  );
  const middleware = (req, res, next) => {
    if (!files.length || existsSync(path.join(publicDir, 'demo/scene.json'))) return next();
    const url = (req.url || '').split('?')[0];
    if (url === '/demo/scene.json') {
      res.setHeader('Content-Type', 'application/json');
      res.end(JSON.stringify({ name: 'dev fallback', files: files.map((f) => path.basename(f)) }));
      return;
    }
    const hit = files.find((f) => url === `/demo/${path.basename(f)}`);
    if (!hit) return next();
    res.setHeader('Content-Type', 'text/plain');
    res.end(readFileSync(hit));
  };
  return {
    name: 'duet-dev-demo-fallback',
    configureServer(server) {
      server.middlewares.use(middleware);
    },
    configurePreviewServer(server) {
      server.middlewares.use(middleware);
    },
  };
}

export default defineConfig({
  root: webDir,
  publicDir,
  plugins: [react(), devDemoFallback()],
  build: {
    outDir: path.resolve(webDir, '../build/web'),
    emptyOutDir: true,
    target: 'es2022',
    chunkSizeWarningLimit: 1200, // three.js alone is ~700 kB minified
  },
  worker: {
    // Built workers are classic scripts: the solver worker loads the Emscripten module with
    // importScripts(), which module workers lack, and the server's CSP (script-src 'self')
    // rules out evaluating it as a string. The dev server serves workers unbundled, as ES
    // modules, so there the solver client has to start it with { type: 'module' }.
    format: 'iife',
  },
  server: {
    headers: isolationHeaders,
    fs: { allow: [path.resolve(webDir, '..')] },
  },
  preview: {
    headers: isolationHeaders,
  },
});

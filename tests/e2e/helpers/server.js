// Starts the app's real server (node server/main.js) on a free port with a throwaway DATA_DIR,
// or `vite preview` when DUET_E2E_SERVER=preview (front-end work before the server exists).
// Both serve build/web; build it first: npx vite build --config web/vite.config.js
import { spawn } from 'node:child_process';
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const REPO_ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../../..');
export const BUILD_DIR = path.join(REPO_ROOT, 'build/web');

export function freePort() {
  return new Promise((resolve, reject) => {
    const srv = net.createServer();
    srv.unref();
    srv.on('error', reject);
    srv.listen(0, '127.0.0.1', () => {
      const { port } = srv.address();
      srv.close(() => resolve(port));
    });
  });
}

async function waitForHttp(url, child, output, timeoutMs) {
  const deadline = Date.now() + timeoutMs;
  let lastError = null;
  while (Date.now() < deadline) {
    if (child.exitCode !== null) {
      throw new Error(`server exited with code ${child.exitCode} before answering:\n${output()}`);
    }
    try {
      const res = await fetch(url, { signal: AbortSignal.timeout(2000) });
      if (res.ok) return;
      lastError = new Error(`HTTP ${res.status}`);
    } catch (e) {
      lastError = e;
    }
    await new Promise((r) => setTimeout(r, 150));
  }
  throw new Error(`server did not answer ${url} within ${timeoutMs} ms (${lastError?.message}):\n${output()}`);
}

/**
 * startServer({ kind, env, timeoutMs }) -> { url, port, dataDir, kind, output(), stop() }.
 * kind: 'node' (default; env DUET_E2E_SERVER overrides) or 'preview'.
 */
export async function startServer({ kind = process.env.DUET_E2E_SERVER || 'node', env = {}, timeoutMs = 30_000 } = {}) {
  if (!existsSync(path.join(BUILD_DIR, 'index.html'))) {
    throw new Error(`${BUILD_DIR}/index.html is missing: build first (npx vite build --config web/vite.config.js)`);
  }
  const port = await freePort();
  const dataDir = mkdtempSync(path.join(os.tmpdir(), 'duet-e2e-'));
  const args =
    kind === 'preview'
      ? [
          path.join(REPO_ROOT, 'node_modules/vite/bin/vite.js'),
          'preview',
          '--config',
          'web/vite.config.js',
          '--host',
          '127.0.0.1',
          '--port',
          String(port),
          '--strictPort',
        ]
      : [path.join(REPO_ROOT, 'server/main.js')];
  const child = spawn(process.execPath, args, {
    cwd: REPO_ROOT,
    env: { ...process.env, PORT: String(port), HOST: '127.0.0.1', DATA_DIR: dataDir, LOG_LEVEL: 'warn', ...env },
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let log = '';
  const keep = (chunk) => {
    log = (log + chunk).slice(-20_000);
  };
  child.stdout.on('data', keep);
  child.stderr.on('data', keep);
  const url = `http://127.0.0.1:${port}`;

  const stop = async () => {
    if (child.exitCode === null && child.signalCode === null) {
      const exited = new Promise((r) => child.once('exit', r));
      child.kill('SIGTERM');
      const timer = setTimeout(() => child.kill('SIGKILL'), 5000);
      await exited;
      clearTimeout(timer);
    }
    rmSync(dataDir, { recursive: true, force: true });
  };

  try {
    await waitForHttp(`${url}/`, child, () => log, timeoutMs);
  } catch (e) {
    await stop();
    throw e;
  }
  return { url, port, dataDir, kind, output: () => log, stop };
}

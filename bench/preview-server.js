// vite preview of one built editor folder (web/vite.config.js's COOP/COEP headers), several at
// once (--bypass-lock), each on a free port: what the benchmarks compare builds with in one run.
import { spawn } from 'node:child_process';
import path from 'node:path';
import { freePort, REPO_ROOT } from '../tests/e2e/helpers/server.js';

/** vite preview of one build folder (COOP/COEP from web/vite.config.js) -> { url, stop }. */
export async function preview(dir) {
  const port = await freePort();
  const child = spawn(
    process.execPath,
    [
      path.join(REPO_ROOT, 'node_modules/vite/bin/vite.js'),
      'preview',
      '--config',
      'web/vite.config.js',
      '--outDir',
      path.resolve(REPO_ROOT, dir),
      '--host',
      '127.0.0.1',
      '--port',
      String(port),
      '--strictPort',
      '--bypass-lock',
    ],
    { cwd: REPO_ROOT, stdio: ['ignore', 'ignore', 'pipe'] },
  ); // two builds at once
  let log = '';
  child.stderr.on('data', (d) => {
    log += d;
  });
  const url = `http://127.0.0.1:${port}`;
  for (let i = 0; ; i++) {
    try {
      if ((await fetch(url)).ok) break;
    } catch {
      /* not yet */
    }
    if (child.exitCode !== null || i > 200) throw new Error(`vite preview of ${dir} did not start: ${log}`);
    await new Promise((r) => setTimeout(r, 150));
  }
  const stop = () =>
    new Promise((r) => {
      if (child.exitCode !== null || child.signalCode !== null) {
        r();
        return;
      }
      child.once('exit', r);
      child.kill('SIGTERM');
    });
  return { url, stop };
}

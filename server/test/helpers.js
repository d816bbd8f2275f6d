// Shared helpers for the server tests: a started app on a free port with a temp DATA_DIR, the
// CMU takes (read in place from the shared data folder, never copied into the repo), uploads.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import net from 'node:net';
import { spawn } from 'node:child_process';
import { buildApp } from '../app.js';
import { storeOptions } from './stored.js';

export const repoRoot = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
export const cmuDir = process.env.DUET_DATA_DIR || path.resolve(repoRoot, '../shared/data/cmu');

/** [{ name, path, bytes }] for every *.bvh in the CMU folder. */
export function cmuTakes() {
  const names = fs
    .readdirSync(cmuDir)
    .filter((n) => n.toLowerCase().endsWith('.bvh'))
    .sort();
  if (names.length === 0) throw new Error(`no .bvh files in ${cmuDir}`);
  return names.map((name) => ({
    name,
    path: path.join(cmuDir, name),
    bytes: fs.readFileSync(path.join(cmuDir, name)),
  }));
}

export function tempDataDir() {
  return fs.mkdtempSync(path.join(os.tmpdir(), 'duet-server-test-'));
}

/** Builds and starts the app on 127.0.0.1:<free port>. Returns { app, url, dataDir, close }. */
export async function startApp(opts = {}) {
  const dataDir = opts.dataDir || tempDataDir();
  const app = await buildApp({ dataDir, logger: false, ...storeOptions(dataDir), ...opts });
  await app.listen({ port: 0, host: '127.0.0.1' });
  const { port } = app.server.address();
  return { app, url: `http://127.0.0.1:${port}`, dataDir, close: () => app.close() };
}

/** POST /api/clips with files [{ name, bytes }] (each under its own field name). */
export async function upload(url, files, { headers } = {}) {
  const form = new FormData();
  files.forEach((f, i) => form.append(f.field || `file${i}`, new Blob([f.bytes]), f.name));
  const res = await fetch(`${url}/api/clips`, { method: 'POST', body: form, headers });
  const body = await res.json();
  return { res, body };
}

export async function getJson(url) {
  const res = await fetch(url);
  return { res, body: await res.json() };
}

export function rmrf(dir) {
  fs.rmSync(dir, { recursive: true, force: true });
}

/** A small valid BVH (one joint, two frames) for tests that do not need real motion. */
export function tinyBvh(frames = 2) {
  const lines = [
    'HIERARCHY',
    'ROOT Hips',
    '{',
    '  OFFSET 0 0 0',
    '  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation',
    '  JOINT Chest',
    '  {',
    '    OFFSET 0 10 0',
    '    CHANNELS 3 Zrotation Yrotation Xrotation',
    '    End Site',
    '    {',
    '      OFFSET 0 10 0',
    '    }',
    '  }',
    '}',
    'MOTION',
    `Frames: ${frames}`,
    'Frame Time: 0.033333',
  ];
  for (let i = 0; i < frames; i++) lines.push(`${i} 30 0 0 ${i} 0 0 0 0`);
  return Buffer.from(lines.join('\n') + '\n');
}

/** A BVH of about `mb` MB: a CMU take's motion repeated, with a short last line (malformed). */
export function largeBadBvh(mb) {
  const text = cmuTakes()[0].bytes.toString('latin1').replace(/\r/g, '');
  const [head, motion] = text.split(/\nMOTION\n/);
  const lines = motion.split('\n').slice(2).filter(Boolean);
  const body = [];
  for (let size = 0; size < mb * 1024 * 1024;) {
    const line = lines[body.length % lines.length];
    body.push(line);
    size += line.length + 1;
  }
  body.push('1 2 3');
  return Buffer.from(`${head}\nMOTION\nFrames: ${body.length}\nFrame Time: 0.008333\n${body.join('\n')}\n`, 'latin1');
}

/** A free TCP port on 127.0.0.1. */
export function freePort() {
  return new Promise((resolve, reject) => {
    const srv = net.createServer();
    srv.once('error', reject);
    srv.listen(0, '127.0.0.1', () => {
      const { port } = srv.address();
      srv.close(() => resolve(port));
    });
  });
}

/** Spawns `node server/main.js`; resolves once it prints its URL. */
export function startServer(env) {
  const child = spawn(process.execPath, [path.join(repoRoot, 'server', 'main.js')], {
    env: { ...process.env, LOG_LEVEL: 'warn', HOST: '127.0.0.1', ...env },
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let out = '';
  const exited = new Promise((resolve) => child.once('exit', (code, signal) => resolve({ code, signal })));
  const ready = new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`server did not start:\n${out}`)), 20_000);
    const onData = (d) => {
      out += d;
      if (/listening on http:\/\/\S+/.test(out)) {
        clearTimeout(timer);
        resolve();
      }
    };
    child.stdout.on('data', onData);
    child.stderr.on('data', (d) => (out += d));
    exited.then(({ code, signal }) => reject(new Error(`server exited (${code ?? signal}):\n${out}`)));
  });
  return { child, ready, exited, output: () => out };
}

// One take solved exactly as `duet retarget` solves it: the same command, in a child process
// (a crash of the engine fails the take, not the worker), into a temp folder. Returns the
// written BVH files' bytes and the report.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawn } from 'node:child_process';
import { fileURLToPath } from 'node:url';

const duet = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', 'duet.js');

/** Runs `duet retarget <files> <args> --out <tmp>`; resolves { files: { name: Buffer }, report }. */
export async function runTake(files, args) {
  const out = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-take-'));
  try {
    const report = path.join(out, 'report.json');
    const child = spawn(process.execPath, [duet, 'retarget', ...files, ...args, '--out', out, '--report', report], {
      stdio: ['ignore', 'ignore', 'pipe'],
    });
    let err = '';
    child.stderr.on('data', (d) => (err = (err + d).slice(-4000)));
    const code = await new Promise((resolve) => child.once('exit', (c, s) => resolve(c ?? s)));
    if (code !== 0) throw new Error(`duet retarget exited with ${code}: ${err.trim()}`);
    const bytes = {};
    for (const n of fs.readdirSync(out).sort()) if (n.endsWith('.bvh')) bytes[n] = fs.readFileSync(path.join(out, n));
    return { files: bytes, report: JSON.parse(fs.readFileSync(report, 'utf8')) };
  } finally {
    fs.rmSync(out, { recursive: true, force: true });
  }
}

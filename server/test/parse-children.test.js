// The reader processes of parse-pool.js seen from outside (/proc, Linux): one killed mid-read
// fails only its upload, in the error shape, and is replaced; app close leaves none alive; a
// server killed with SIGKILL leaves none behind either (the readers notice and exit).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { startApp, startServer, upload, rmrf, tinyBvh, largeBadBvh, freePort, tempDataDir } from './helpers.js';

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const hasProc = fs.existsSync('/proc/self/stat');
const skip = !hasProc && 'needs /proc';

/** /proc/<pid>/stat's fields after the command name: [state, ppid, ..., utime (11), stime (12)]. */
function stat(pid) {
  try {
    const text = fs.readFileSync(`/proc/${pid}/stat`, 'utf8');
    return text.slice(text.lastIndexOf(')') + 2).split(' ');
  } catch {
    return null;
  }
}

/** Running (not exited, not a zombie) reader processes whose parent is `ppid`. */
function readerPids(ppid) {
  const out = [];
  for (const name of fs.readdirSync('/proc')) {
    if (!/^\d+$/.test(name)) continue;
    const s = stat(name);
    if (!s || s[0] === 'Z' || Number(s[1]) !== ppid) continue;
    let cmd;
    try {
      cmd = fs.readFileSync(`/proc/${name}/cmdline`, 'utf8');
    } catch {
      continue;
    }
    if (cmd.includes('parse-child.js')) out.push(Number(name));
  }
  return out;
}

const alive = (pid) => {
  const s = stat(pid);
  return s !== null && s[0] !== 'Z';
};
const cpuTicks = (pid) => {
  const s = stat(pid);
  return s ? Number(s[11]) + Number(s[12]) : 0;
};

/** Waits (up to `ms`, looking every `step` ms) for `fn()` to be truthy; -> its last value. */
async function until(fn, ms = 20_000, step = 50) {
  const end = Date.now() + ms;
  let v = fn();
  while (!v && Date.now() < end) {
    await sleep(step);
    v = fn();
  }
  return v;
}

// A malformed BVH the reader needs seconds for (its last frame is short): large, because the
// streaming BVH reader gets through 16 MB in well under a second on a quiet machine.
const slow = largeBadBvh(48);

/** The process `pid`'s resident memory in bytes (/proc/<pid>/status VmRSS); 0 once it is gone. */
function residentBytes(pid) {
  try {
    return 1024 * Number(/^VmRSS:\s+(\d+) kB$/m.exec(fs.readFileSync(`/proc/${pid}/status`, 'utf8'))?.[1] ?? 0);
  } catch {
    return 0;
  }
}

/**
 * Waits until the reader `pid` holds the slow upload: its resident memory grew by the upload's size
 * since `base` (residentBytes), so the job is its own and it is taking it in (the bytes come over
 * the IPC channel, which /proc's read counters do not see). CPU ticks were not that sign: the
 * reader's own work after the warm-up upload could pass a few ticks before the job came, and a kill
 * then hit an idle reader (CI saw the upload read by its replacement, a 400). Looked at every 5 ms:
 * taking in and reading the 48 MB takes the reader tenths of a second.
 */
const busy = (pid, base) => until(() => residentBytes(pid) >= base + slow.length, 20_000, 5);

test(
  'a reader killed from outside mid-read: its upload is a 500 in the error shape; the next one works',
  { skip },
  async () => {
    const app = await startApp({ parseWorkers: 1 });
    try {
      const warm = await upload(app.url, [{ name: 'warm.bvh', bytes: tinyBvh() }]);
      assert.equal(warm.res.status, 201, JSON.stringify(warm.body));
      const [pid] = readerPids(process.pid);
      assert.ok(pid, 'a reader process is running');
      const base = residentBytes(pid);
      const up = upload(app.url, [{ name: 'victim.bvh', bytes: slow }]);
      assert.ok(await busy(pid, base), 'the reader started reading');
      process.kill(pid, 'SIGKILL');
      const { res, body } = await up;
      assert.equal(res.status, 500, JSON.stringify(body));
      assert.deepEqual(Object.keys(body).sort(), ['detail', 'error']);
      assert.equal(body.error, 'reader_failed');
      assert.match(body.detail, /^victim\.bvh: the process reading this file stopped unexpectedly/);
      // Replaced at once, before any upload asks for it (the pool stays warm).
      assert.ok(await until(() => readerPids(process.pid).some((p) => p !== pid)), 'a new reader started');
      const ok = await upload(app.url, [{ name: 'after.bvh', bytes: tinyBvh() }]);
      assert.equal(ok.res.status, 201, JSON.stringify(ok.body));
      const now = readerPids(process.pid);
      assert.equal(now.length, 1);
      assert.notEqual(now[0], pid, 'a new reader replaced the killed one');
    } finally {
      await app.close();
      rmrf(app.dataDir);
    }
  },
);

test('app close leaves no reader process alive, idle or busy', { skip }, async () => {
  const app = await startApp({ parseWorkers: 2 });
  let pids = [];
  try {
    // Two uploads at once start both readers; then one of them is kept busy through the close.
    const both = await Promise.all([1, 2].map((i) => upload(app.url, [{ name: `w${i}.bvh`, bytes: tinyBvh() }])));
    for (const { res, body } of both) assert.equal(res.status, 201, JSON.stringify(body));
    pids = readerPids(process.pid);
    assert.ok(pids.length >= 1, 'reader processes are running');
    const base = new Map(pids.map((p) => [p, cpuTicks(p)]));
    const up = upload(app.url, [{ name: 'long.bvh', bytes: slow }]).catch((err) => ({ err }));
    await until(() => pids.some((p) => cpuTicks(p) > base.get(p) + 20));
    await app.close();
    const answer = await up;
    if (answer.body) assert.ok(answer.body.error && answer.body.detail, JSON.stringify(answer.body));
  } finally {
    await app.close();
    rmrf(app.dataDir);
  }
  assert.deepEqual(pids.filter(alive), [], 'every reader has exited');
  assert.deepEqual(readerPids(process.pid), []);
});

test('a server killed with SIGKILL mid-read leaves no reader behind', { skip }, async () => {
  const dataDir = tempDataDir();
  const port = await freePort();
  const url = `http://127.0.0.1:${port}`;
  const server = startServer({ PORT: String(port), DATA_DIR: dataDir, PARSE_WORKERS: '1' });
  let pids = [];
  try {
    await server.ready;
    const warm = await upload(url, [{ name: 'warm.bvh', bytes: tinyBvh() }]);
    assert.equal(warm.res.status, 201, JSON.stringify(warm.body));
    pids = readerPids(server.child.pid);
    assert.equal(pids.length, 1, 'the server runs one reader');
    const base = residentBytes(pids[0]);
    const up = upload(url, [{ name: 'long.bvh', bytes: slow }]).catch((err) => ({ err }));
    assert.ok(await busy(pids[0], base), 'the reader started reading');
    server.child.kill('SIGKILL');
    await server.exited;
    await up;
    assert.ok(await until(() => !alive(pids[0])), 'the orphaned reader exited');
  } finally {
    if (server.child.exitCode === null && server.child.signalCode === null) server.child.kill('SIGKILL');
    for (const pid of pids.filter(alive)) process.kill(pid, 'SIGKILL');
    rmrf(dataDir);
  }
});

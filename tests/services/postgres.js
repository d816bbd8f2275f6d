// A throw-away PostgreSQL 15 cluster for tests and benchmarks: initdb into a temp folder, the
// server on a free 127.0.0.1 port, removed on stop. initdb refuses to run as root, so as root
// the cluster is made and run by the `postgres` user (the folder is handed to it).
// Debian's postgresql-15 (scripts/setup.sh --test installs it) provides the binaries.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync, spawnSync } from 'node:child_process';
import { freePort } from './ports.js';

const PG_BIN = process.env.DUET_PG_BIN || '/usr/lib/postgresql/15/bin';

function asPostgres(cmd, args, opts = {}) {
  const root = process.getuid?.() === 0;
  const [file, argv] = root ? ['runuser', ['-u', 'postgres', '--', cmd, ...args]] : [cmd, args];
  const r = spawnSync(file, argv, { encoding: 'utf8', ...opts });
  if (r.status !== 0) {
    const said = (r.stderr || r.stdout || '').slice(-2000);
    throw new Error(`${path.basename(cmd)} failed (${r.status ?? r.error?.code}): ${said}`);
  }
  return r.stdout;
}

/** Starts a cluster. Returns { url, port, dir, stop() }; throws (with initdb's or pg_ctl's words) if it cannot. */
export async function startPostgres({ maxConnections = 300 } = {}) {
  const initdb = path.join(PG_BIN, 'initdb');
  if (!fs.existsSync(initdb)) throw new Error(`${initdb} is missing: run scripts/setup.sh --test (postgresql-15)`);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-pg-'));
  if (process.getuid?.() === 0) execFileSync('chown', ['postgres:postgres', dir]);
  const data = path.join(dir, 'data');
  const port = await freePort();
  asPostgres(initdb, ['-D', data, '-U', 'postgres', '-A', 'trust', '--no-sync', '-E', 'UTF8', '--locale=C.UTF-8']);
  // Tests only: no fsync (the data is thrown away), sockets in the temp folder, TCP on loopback.
  const opts =
    `-p ${port} -k ${dir} -c listen_addresses=127.0.0.1 -c fsync=off -c synchronous_commit=off ` +
    `-c full_page_writes=off -c max_connections=${maxConnections}`;
  asPostgres(path.join(PG_BIN, 'pg_ctl'), [
    '-D',
    data,
    '-o',
    opts,
    '-l',
    path.join(dir, 'log'),
    '-w',
    '-t',
    '60',
    'start',
  ]);
  let stopped = false;
  return {
    url: `postgres://postgres@127.0.0.1:${port}/postgres`,
    port,
    dir,
    stop() {
      if (stopped) return;
      stopped = true;
      try {
        asPostgres(path.join(PG_BIN, 'pg_ctl'), ['-D', data, '-m', 'immediate', '-w', 'stop']);
      } finally {
        fs.rmSync(dir, { recursive: true, force: true });
      }
    },
  };
}

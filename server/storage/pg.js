// Metadata in PostgreSQL (DATABASE_URL): the same queries as db.js's SQLite ones, async.
// Every multi-statement write is one transaction, as there. withLock(key) is a transaction
// holding a PostgreSQL advisory lock, so it excludes holders in every server process; the
// queries made inside it (and inside tx()) run on that transaction's connection, found
// through AsyncLocalStorage, so the routes need not pass a client around.
import { AsyncLocalStorage } from 'node:async_hooks';
import pg from 'pg';
import { migrate } from './pg-migrations.js';

const CLIP_COLUMNS = 'id, name, format, characters, joints, frames, fps, size, sha256, uploaded_at';
const ident = (name) => {
  if (!/^[a-z_][a-z0-9_]{0,62}$/.test(name)) {
    throw new Error(`DATABASE_SCHEMA must be a plain lower-case name, got ${name}`);
  }
  return name;
};

export async function openPgMetadata({ url, schema = 'public', poolMax = 10, log = console }) {
  const pool = new pg.Pool({
    connectionString: url,
    max: poolMax,
    // Also the wait for a free connection under load; a database that is down refuses at once (503).
    connectionTimeoutMillis: 30_000,
    options: `-c search_path=${ident(schema)}`,
  });
  // An idle connection dropped by a restarting server must not crash the process.
  pool.on('error', (err) => log.warn?.({ err: err.message }, 'postgres: idle connection lost'));
  const boot = await pool.connect();
  try {
    await boot.query(`CREATE SCHEMA IF NOT EXISTS ${ident(schema)}`);
    const applied = await migrate(boot);
    if (applied.length) log.info?.(`postgres: applied migrations ${applied.join(', ')}`);
  } finally {
    boot.release();
  }

  const als = new AsyncLocalStorage();
  const db = () => als.getStore() || pool;
  const query = async (sql, params) => (await db().query(sql, params)).rows;

  /** fn() in a transaction (or inside the one already open in this async context). */
  async function tx(fn) {
    if (als.getStore()) return fn();
    const client = await pool.connect();
    let broken = false;
    try {
      await client.query('BEGIN');
      const out = await als.run(client, fn);
      await client.query('COMMIT');
      return out;
    } catch (err) {
      await client.query('ROLLBACK').catch(() => {
        broken = true;
      });
      throw err;
    } finally {
      client.release(broken);
    }
  }

  async function withLock(key, fn) {
    return tx(async () => {
      await query("SELECT pg_advisory_xact_lock(hashtextextended('duet:' || $1, 0))", [key]);
      return fn();
    });
  }

  const clipRow = (r) => r && { ...r, size: Number(r.size), characters: JSON.parse(r.characters) };
  const q = {
    insertClips: (rows) =>
      tx(async () => {
        for (const r of rows) {
          await query(
            `INSERT INTO clips (id, token_hash, name, format, characters, joints, frames, fps, size, sha256,
          uploaded_at) VALUES ($1,$2,$3,$4,$5,$6,$7,$8,$9,$10,$11)`,
            [
              r.id,
              r.token_hash,
              r.name,
              r.format,
              r.characters,
              r.joints,
              r.frames,
              r.fps,
              r.size,
              r.sha256,
              r.uploaded_at,
            ],
          );
        }
      }),
    getClip: async (id) =>
      clipRow((await query(`SELECT ${CLIP_COLUMNS}, token_hash FROM clips WHERE id = $1`, [id]))[0]) || null,
    /** Deletes a clip and its links to shares; returns how many shares named it. */
    deleteClip: (id) =>
      tx(async () => {
        const [{ n }] = await query('SELECT COUNT(*)::int AS n FROM share_clips WHERE clip_id = $1', [id]);
        await query('DELETE FROM share_clips WHERE clip_id = $1', [id]);
        await query('DELETE FROM clips WHERE id = $1', [id]);
        return n;
      }),
    deleteShare: (id) =>
      tx(async () => {
        await query('DELETE FROM share_clips WHERE share_id = $1', [id]);
        return (await db().query('DELETE FROM shares WHERE id = $1', [id])).rowCount > 0;
      }),
    clipTokenHash: async (id) =>
      (await query('SELECT token_hash FROM clips WHERE id = $1', [id]))[0]?.token_hash ?? null,
    shaInUse: async (sha) => (await query('SELECT 1 FROM clips WHERE sha256 = $1 LIMIT 1', [sha])).length > 0,
    allClipShas: async () => new Set((await query('SELECT DISTINCT sha256 FROM clips')).map((r) => r.sha256)),
    sharesUsingClip: async (id) =>
      (await query('SELECT share_id FROM share_clips WHERE clip_id = $1 LIMIT 5', [id])).map((r) => r.share_id),
    /** Inside a transaction the found rows stay locked against delete until it ends. */
    missingClips: async (ids) => {
      if (ids.length === 0) return [];
      const lock = als.getStore() ? ' FOR KEY SHARE' : '';
      const found = new Set((await query(`SELECT id FROM clips WHERE id = ANY($1)${lock}`, [ids])).map((r) => r.id));
      return ids.filter((id) => !found.has(id));
    },
    /** `check` runs first inside the transaction (a promise here) and may throw to abort it. */
    insertShare: (row, clipIds, check) =>
      tx(async () => {
        await check?.();
        await query(
          `INSERT INTO shares (id, doc, result_file, result_bytes, created_at, token_hash)
        VALUES ($1,$2,$3,$4,$5,$6)`,
          [row.id, row.doc, row.result_file, row.result_bytes, row.created_at, row.token_hash],
        );
        for (const clipId of clipIds) {
          await query('INSERT INTO share_clips (share_id, clip_id) VALUES ($1, $2) ON CONFLICT DO NOTHING', [
            row.id,
            clipId,
          ]);
        }
      }),
    getShare: async (id) => {
      const r = (
        await query('SELECT id, doc, result_file, result_bytes, created_at, token_hash FROM shares WHERE id = $1', [id])
      )[0];
      return r ? { ...r, result_bytes: r.result_bytes === null ? null : Number(r.result_bytes) } : null;
    },
    allShareFiles: async () =>
      new Set((await query('SELECT result_file FROM shares WHERE result_file IS NOT NULL')).map((r) => r.result_file)),
  };

  return { q, withLock, tx, pool, close: () => pool.end() };
}

// PostgreSQL schema, as numbered migrations applied once each, in order, on start (the
// `schema_migrations` table records them). Version 1 is db.js's SQLite schema column for
// column (same names and meaning, TEXT JSON and ISO 8601 times kept as text, so rows read the
// same from either store); a change to one schema is a new migration here and its twin there.

export const MIGRATIONS = [
  {
    version: 1,
    name: 'clips, shares, share_clips (db.js SCHEMA with token_hash on shares)',
    sql: `
CREATE TABLE clips (
  id          TEXT PRIMARY KEY,
  token_hash  TEXT NOT NULL,
  name        TEXT NOT NULL,
  format      TEXT NOT NULL,
  characters  TEXT NOT NULL,
  joints      INTEGER NOT NULL,
  frames      INTEGER NOT NULL,
  fps         DOUBLE PRECISION NOT NULL,
  size        BIGINT NOT NULL,
  sha256      TEXT NOT NULL,
  uploaded_at TEXT NOT NULL
);
CREATE INDEX clips_sha256 ON clips(sha256);
CREATE TABLE shares (
  id           TEXT PRIMARY KEY,
  doc          TEXT NOT NULL,
  result_file  TEXT,
  result_bytes BIGINT,
  created_at   TEXT NOT NULL,
  token_hash   TEXT
);
CREATE TABLE share_clips (
  share_id TEXT NOT NULL REFERENCES shares(id),
  clip_id  TEXT NOT NULL REFERENCES clips(id),
  PRIMARY KEY (share_id, clip_id)
);
CREATE INDEX share_clips_clip ON share_clips(clip_id);`,
  },
  {
    version: 2,
    name: 'batch_takes, batch_results (duet batch; no SQLite twin: local batches write files)',
    sql: `
CREATE TABLE batch_takes (
  batch     TEXT NOT NULL,
  take      TEXT NOT NULL,
  files     TEXT NOT NULL,             -- JSON array of the take's clip paths
  args      TEXT NOT NULL,             -- JSON array of the duet retarget arguments
  queued_at TEXT NOT NULL,
  PRIMARY KEY (batch, take)
);
CREATE TABLE batch_results (
  batch       TEXT NOT NULL,
  take        TEXT NOT NULL,
  files       TEXT NOT NULL,           -- JSON { "<name>.bvh": "<sha256>" }: bytes in the bucket's results/
  report      TEXT NOT NULL,           -- duet retarget's JSON report
  worker      TEXT NOT NULL,
  finished_at TEXT NOT NULL,
  PRIMARY KEY (batch, take),           -- one result per take, however often its job ran
  FOREIGN KEY (batch, take) REFERENCES batch_takes(batch, take)
);`,
  },
  {
    version: 3,
    name: 'rate_limits (the write rate limit per deployment; SQLite has none: one process counts in memory)',
    sql: `
CREATE TABLE rate_limits (
  key          TEXT PRIMARY KEY,       -- the rate-limit plugin's key (the client address)
  count        INTEGER NOT NULL,
  window_start TIMESTAMPTZ NOT NULL
);`,
  },
];

// Any constant: every server process takes this lock while it migrates, so two starting at
// once do not both create the tables.
const MIGRATION_LOCK = 0x64756574; // 'duet'

/** Applies the migrations `client` has not seen yet, in one transaction. Returns the versions applied. */
export async function migrate(client) {
  await client.query('BEGIN');
  try {
    await client.query('SELECT pg_advisory_xact_lock($1)', [MIGRATION_LOCK]);
    await client.query(`CREATE TABLE IF NOT EXISTS schema_migrations (
      version INTEGER PRIMARY KEY, name TEXT NOT NULL, applied_at TIMESTAMPTZ NOT NULL DEFAULT now())`);
    const done = new Set((await client.query('SELECT version FROM schema_migrations')).rows.map((r) => r.version));
    const applied = [];
    for (const m of MIGRATIONS) {
      if (done.has(m.version)) continue;
      await client.query(m.sql);
      await client.query('INSERT INTO schema_migrations (version, name) VALUES ($1, $2)', [m.version, m.name]);
      applied.push(m.version);
    }
    await client.query('COMMIT');
    return applied;
  } catch (err) {
    await client.query('ROLLBACK').catch(() => {});
    throw err;
  }
}

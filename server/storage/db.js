// The SQLite metadata store (better-sqlite3, WAL). Bytes live in files next to it (blobs.js);
// a row is only written after its bytes are durable on disk.
import Database from 'better-sqlite3';

const SCHEMA = `
CREATE TABLE IF NOT EXISTS clips (
  id          TEXT PRIMARY KEY,
  token_hash  TEXT NOT NULL,          -- sha256 hex of the owner token; the token is never stored
  name        TEXT NOT NULL,          -- the uploaded file name (metadata only, never a path)
  format      TEXT NOT NULL,          -- 'bvh' | 'fbx' (| 'glb' | 'gltf' for a rig, frames 0)
  characters  TEXT NOT NULL,          -- JSON array of character names
  joints      INTEGER NOT NULL,       -- joints over all characters, End Sites excluded
  frames      INTEGER NOT NULL,
  fps         REAL NOT NULL,
  size        INTEGER NOT NULL,       -- bytes
  sha256      TEXT NOT NULL,          -- storage key: DATA_DIR/clips/<sha256>
  uploaded_at TEXT NOT NULL           -- ISO 8601
);
CREATE INDEX IF NOT EXISTS clips_sha256 ON clips(sha256);

CREATE TABLE IF NOT EXISTS shares (
  id           TEXT PRIMARY KEY,
  doc          TEXT NOT NULL,         -- JSON { scene, settings, edits, result (without data) }
  result_file  TEXT,                  -- file name under DATA_DIR/shares/, null without result data
  result_bytes INTEGER,
  created_at   TEXT NOT NULL,
  token_hash   TEXT                   -- sha256 hex of the share's owner token (null: made before tokens)
);

-- The clips a share names that are still stored (a deleted clip's rows go with it).
CREATE TABLE IF NOT EXISTS share_clips (
  share_id TEXT NOT NULL REFERENCES shares(id),
  clip_id  TEXT NOT NULL REFERENCES clips(id),
  PRIMARY KEY (share_id, clip_id)
);
CREATE INDEX IF NOT EXISTS share_clips_clip ON share_clips(clip_id);
`;

export function openDatabase(file) {
  const db = new Database(file);
  db.pragma('journal_mode = WAL');
  db.pragma('synchronous = FULL'); // a 201 means the row survives a power cut
  db.pragma('foreign_keys = ON');
  db.pragma('busy_timeout = 5000');
  db.exec(SCHEMA);
  // Data folders made before shares had owner tokens: add the column (old shares keep null,
  // so nobody can delete them through the API).
  if (
    !db
      .prepare('PRAGMA table_info(shares)')
      .all()
      .some((c) => c.name === 'token_hash')
  ) {
    db.exec('ALTER TABLE shares ADD COLUMN token_hash TEXT');
  }
  return db;
}

const CLIP_COLUMNS = 'id, name, format, characters, joints, frames, fps, size, sha256, uploaded_at';

/** Prepared statements with small, named jobs. */
export function makeQueries(db) {
  const s = {
    insertClip: db.prepare(`INSERT INTO clips (id, token_hash, name, format, characters, joints, frames,
      fps, size, sha256, uploaded_at) VALUES (@id, @token_hash, @name, @format, @characters, @joints,
      @frames, @fps, @size, @sha256, @uploaded_at)`),
    getClip: db.prepare(`SELECT ${CLIP_COLUMNS}, token_hash FROM clips WHERE id = ?`),
    deleteClip: db.prepare('DELETE FROM clips WHERE id = ?'),
    unlinkClip: db.prepare('DELETE FROM share_clips WHERE clip_id = ?'),
    countSharesUsing: db.prepare('SELECT COUNT(*) AS n FROM share_clips WHERE clip_id = ?'),
    countSha: db.prepare('SELECT COUNT(*) AS n FROM clips WHERE sha256 = ?'),
    allSha: db.prepare('SELECT DISTINCT sha256 FROM clips'),
    sharesUsingClip: db.prepare('SELECT share_id FROM share_clips WHERE clip_id = ? LIMIT 5'),
    insertShare: db.prepare(`INSERT INTO shares (id, doc, result_file, result_bytes, created_at, token_hash)
      VALUES (@id, @doc, @result_file, @result_bytes, @created_at, @token_hash)`),
    deleteShare: db.prepare('DELETE FROM shares WHERE id = ?'),
    unlinkShare: db.prepare('DELETE FROM share_clips WHERE share_id = ?'),
    insertShareClip: db.prepare('INSERT OR IGNORE INTO share_clips (share_id, clip_id) VALUES (?, ?)'),
    getShare: db.prepare('SELECT id, doc, result_file, result_bytes, created_at, token_hash FROM shares WHERE id = ?'),
    allShareFiles: db.prepare('SELECT result_file FROM shares WHERE result_file IS NOT NULL'),
    clipExists: db.prepare('SELECT 1 FROM clips WHERE id = ?'),
    clipTokenHash: db.prepare('SELECT token_hash FROM clips WHERE id = ?'),
  };

  return {
    insertClips: db.transaction((rows) => {
      for (const row of rows) s.insertClip.run(row);
    }),
    getClip: (id) => {
      const row = s.getClip.get(id);
      if (!row) return null;
      return { ...row, characters: JSON.parse(row.characters) };
    },
    /** Deletes a clip and its links to shares; returns how many shares named it. */
    deleteClip: db.transaction((id) => {
      const shares = s.countSharesUsing.get(id).n;
      s.unlinkClip.run(id);
      s.deleteClip.run(id);
      return shares;
    }),
    /** Deletes a share and its links; true when there was one. */
    deleteShare: db.transaction((id) => {
      s.unlinkShare.run(id);
      return s.deleteShare.run(id).changes > 0;
    }),
    clipTokenHash: (id) => s.clipTokenHash.get(id)?.token_hash ?? null,
    shaInUse: (sha) => s.countSha.get(sha).n > 0,
    allClipShas: () => new Set(s.allSha.all().map((r) => r.sha256)),
    sharesUsingClip: (id) => s.sharesUsingClip.all(id).map((r) => r.share_id),
    missingClips: (ids) => ids.filter((id) => !s.clipExists.get(id)),
    /** `check` runs first inside the transaction and may throw to abort it. */
    insertShare: db.transaction((row, clipIds, check) => {
      check?.();
      s.insertShare.run(row);
      for (const clipId of clipIds) s.insertShareClip.run(row.id, clipId);
    }),
    getShare: (id) => s.getShare.get(id) || null,
    allShareFiles: () => new Set(s.allShareFiles.all().map((r) => r.result_file)),
  };
}

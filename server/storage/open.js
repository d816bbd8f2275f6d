// Picks the store from the settings: the embedded one (SQLite + files under DATA_DIR) unless
// DATABASE_URL and S3_BUCKET are set, then PostgreSQL + the S3-compatible bucket. Setting one
// without the other is refused: the studio store exists so that several processes share
// state, which needs both halves shared.
import { openStore } from './store.js';

export async function openStorage({ dataDir, log, fsp, databaseUrl, s3Bucket, ...studio }) {
  if (!databaseUrl && !s3Bucket) return openStore(dataDir, log, { fsp });
  if (!databaseUrl || !s3Bucket || !studio.s3Endpoint) {
    throw new Error(
      'DATABASE_URL, S3_ENDPOINT and S3_BUCKET go together (PostgreSQL for metadata, the bucket ' +
        'for bytes); set all three, or none for the embedded store under DATA_DIR.',
    );
  }
  const { openPgS3Store } = await import('./pg-s3.js'); // the embedded default loads no pg or AWS code
  return openPgS3Store({ databaseUrl, s3Bucket, log, ...studio });
}

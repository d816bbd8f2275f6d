// Every server setting, its environment variable and its default, declared once. main.js reads
// them from the environment; buildApp() takes the same names as options and falls back to
// these defaults; server/README.md documents them. MAX_FRAMES is the readers' own setting
// (core/formats/limits.js FRAME_LIMIT: the CLI reads it too); the server checks and passes it on.
import { FRAME_LIMIT } from '../core/formats/limits.js';

export const SETTINGS = {
  port: { env: 'PORT', default: 8080 },
  host: { env: 'HOST', default: '0.0.0.0', text: true },
  dataDir: { env: 'DATA_DIR', default: null, text: true }, // null: <repo>/data (main.js)
  maxUploadMb: { env: 'MAX_UPLOAD_MB', default: 64 },
  maxFrames: { env: FRAME_LIMIT.env, default: FRAME_LIMIT.default }, // frames of one clip an upload may hold
  writeRateLimitMax: { env: 'WRITE_RATE_LIMIT_MAX', default: 300 }, // 0: no limit
  writeRateLimitWindowMs: { env: 'WRITE_RATE_LIMIT_WINDOW_MS', default: 60_000 },
  logLevel: { env: 'LOG_LEVEL', default: 'warn', text: true },
  // A whole request, body included, must arrive within this (64 MB in 120 s is 4.5 Mbit/s);
  // a client dripping bytes cannot hold a connection longer.
  requestTimeoutMs: { env: 'REQUEST_TIMEOUT_MS', default: 120_000 },
  // The request line and headers must arrive within this.
  headersTimeoutMs: { env: 'HEADERS_TIMEOUT_MS', default: 20_000 },
  // A connection with no bytes moving either way for this long is dropped (a stalled upload).
  idleTimeoutMs: { env: 'IDLE_TIMEOUT_MS', default: 30_000 },
  // How long a keep-alive connection waits for its next request.
  keepAliveTimeoutMs: { env: 'KEEP_ALIVE_TIMEOUT_MS', default: 5_000 },
  // Uploads (POST /api/clips) one client address may have in flight at once.
  maxUploadsPerClient: { env: 'MAX_UPLOADS_PER_CLIENT', default: 4 },
  // Child processes that read uploads (off the event loop; parse-pool.js), and the limits of one read.
  parseWorkers: { env: 'PARSE_WORKERS', default: 2 },
  parseTimeoutMs: { env: 'PARSE_TIMEOUT_MS', default: 60_000 },
  parseMemoryMb: { env: 'PARSE_MEMORY_MB', default: 1024 }, // a reader process's heap (--max-old-space-size)
  // The studio store (storage/pg-s3.js): all of DATABASE_URL, S3_ENDPOINT, S3_BUCKET, or none
  // for the embedded one. Credentials: the standard AWS_ACCESS_KEY_ID / AWS_SECRET_ACCESS_KEY.
  databaseUrl: { env: 'DATABASE_URL', default: null, text: true }, // postgres://user:pw@host:5432/db
  databaseSchema: { env: 'DATABASE_SCHEMA', default: 'public', text: true },
  databasePoolMax: { env: 'DATABASE_POOL_MAX', default: 10 }, // connections per server process
  s3Endpoint: { env: 'S3_ENDPOINT', default: null, text: true }, // http://host:8333
  s3Bucket: { env: 'S3_BUCKET', default: null, text: true },
  s3Region: { env: 'AWS_REGION', default: 'us-east-1', text: true },
  s3Prefix: { env: 'S3_PREFIX', default: '', text: true }, // key prefix, e.g. 'duet/' to share a bucket
  // An object no row names is removed once older than this: younger ones may belong to an
  // upload another process is about to insert the row of.
  orphanGraceMs: { env: 'ORPHAN_GRACE_MS', default: 3_600_000 },
  sweepIntervalMs: { env: 'SWEEP_INTERVAL_MS', default: 600_000 }, // 0: only at start
  // Batch retargeting (`duet batch`, `duet worker`) on pg-boss, in the studio's PostgreSQL.
  jobsSchema: { env: 'JOBS_SCHEMA', default: 'pgboss', text: true },
  // A job still running after this is taken for dead (its worker killed) and retried elsewhere.
  jobExpireSeconds: { env: 'JOB_EXPIRE_SECONDS', default: 1800 },
  jobRetryLimit: { env: 'JOB_RETRY_LIMIT', default: 3 },
  // How often pg-boss looks for expired jobs (and archives finished ones).
  jobMaintenanceSeconds: { env: 'JOB_MAINTENANCE_SECONDS', default: 30 },
};

export const DEFAULTS = Object.fromEntries(Object.entries(SETTINGS).map(([k, v]) => [k, v.default]));

/** The settings from an environment; a bad number is an Error naming the variable. */
export function settingsFromEnv(env = process.env) {
  const out = {};
  for (const [key, { env: name, default: fallback, text }] of Object.entries(SETTINGS)) {
    const raw = env[name];
    if (raw === undefined || raw === '') {
      out[key] = fallback;
    } else if (text) {
      out[key] = raw;
    } else {
      const n = Number(raw);
      if (!Number.isFinite(n) || n < 0) {
        throw new Error(`${name} must be a non-negative number, got ${JSON.stringify(raw)}`);
      }
      out[key] = n;
    }
  }
  return out;
}

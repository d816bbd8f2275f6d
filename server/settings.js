// Every server setting, its environment variable and its default, declared once. main.js reads
// them from the environment; buildApp() takes the same names as options and falls back to
// these defaults; server/README.md documents them.

export const SETTINGS = {
  port: { env: 'PORT', default: 8080 },
  host: { env: 'HOST', default: '0.0.0.0', text: true },
  dataDir: { env: 'DATA_DIR', default: null, text: true }, // null: <repo>/data (main.js)
  maxUploadMb: { env: 'MAX_UPLOAD_MB', default: 64 },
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
      if (!Number.isFinite(n) || n < 0) throw new Error(`${name} must be a non-negative number, got ${JSON.stringify(raw)}`);
      out[key] = n;
    }
  }
  return out;
}

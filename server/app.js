// buildApp(): the whole server as a Fastify instance that is not listening yet (tests use it).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import Fastify from 'fastify';
import multipart from '@fastify/multipart';
import rateLimit from '@fastify/rate-limit';
import { installSecurityHeaders } from './headers.js';
import { installErrorHandlers, ApiError } from './errors.js';
import { openStorage } from './storage/open.js';
import { inThread } from './clip-reader.js';
import { parsePool } from './parse-pool.js';
import { DEFAULTS } from './settings.js';
import { timeoutOptions, keepBusyConnections } from './timeouts.js';
import healthRoutes from './routes/health.js';
import clipRoutes from './routes/clips.js';
import shareRoutes from './routes/shares.js';
import staticRoutes from './routes/static.js';

const REPO_ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const WRITE_METHODS = new Set(['POST', 'PUT', 'PATCH', 'DELETE']);
const VERSION = JSON.parse(fs.readFileSync(path.join(REPO_ROOT, 'package.json'), 'utf8')).version;

/**
 * Options not given take their defaults from settings.js (which says what each one means).
 * @param {object} opts
 * @param {string} opts.dataDir            folder for duet.sqlite, clips/, shares/ (created)
 * @param {number} [opts.maxUploadMb]      upload limit (MiB); larger uploads get 413
 * @param {number} [opts.maxFrames]        frames of one clip (MAX_FRAMES); longer clips get 400
 * @param {string} [opts.staticDir]        the built web app (build/web); missing -> 503 on /
 * @param {boolean|object} [opts.logger]   Fastify logger option
 * @param {{max:number,timeWindowMs:number}|false} [opts.writeRateLimit]  per-IP limit on POST/DELETE
 * @param {number} [opts.requestTimeoutMs] [opts.headersTimeoutMs] [opts.idleTimeoutMs] [opts.keepAliveTimeoutMs]
 * @param {number} [opts.maxUploadsPerClient]  concurrent uploads per client address
 * @param {number} [opts.parseWorkers] [opts.parseTimeoutMs] [opts.parseMemoryMb]  the upload readers
 * @param {Function} [opts.readClipFile]   a reader run in this thread instead of the reader processes (tests only)
 * @param {object} [opts.blobFs]           the promises-fs clip and share bytes go through (tests only)
 * @param {string} [opts.databaseUrl] [opts.s3Endpoint] [opts.s3Bucket] ...  the studio store (settings.js)
 */
export async function buildApp({
  dataDir,
  maxUploadMb = DEFAULTS.maxUploadMb,
  maxFrames = DEFAULTS.maxFrames,
  staticDir = null,
  logger = false,
  writeRateLimit = { max: DEFAULTS.writeRateLimitMax, timeWindowMs: DEFAULTS.writeRateLimitWindowMs },
  requestTimeoutMs = DEFAULTS.requestTimeoutMs,
  headersTimeoutMs = DEFAULTS.headersTimeoutMs,
  idleTimeoutMs = DEFAULTS.idleTimeoutMs,
  keepAliveTimeoutMs = DEFAULTS.keepAliveTimeoutMs,
  maxUploadsPerClient = DEFAULTS.maxUploadsPerClient,
  parseWorkers = DEFAULTS.parseWorkers,
  parseTimeoutMs = DEFAULTS.parseTimeoutMs,
  parseMemoryMb = DEFAULTS.parseMemoryMb,
  readClipFile = null,
  blobFs = undefined,
  ...storage // databaseUrl, s3Bucket, ...: settings.js's storage settings
} = {}) {
  if (!dataDir) throw new Error('buildApp: dataDir is required');
  if (!(maxUploadMb > 0)) throw new Error('buildApp: maxUploadMb must be a positive number');
  if (!(Number.isInteger(maxFrames) && maxFrames > 0)) throw new Error('buildApp: maxFrames must be a whole number');
  fs.mkdirSync(dataDir, { recursive: true });
  const maxUploadBytes = Math.floor(maxUploadMb * 1024 * 1024);

  const app = Fastify({
    logger,
    bodyLimit: 1024 * 1024, // JSON bodies; the share route raises it, uploads count their own bytes
    return503OnClosing: true,
    // Schemas check types as sent: no "42" for 42, and unknown properties are refused, not dropped.
    ajv: { customOptions: { coerceTypes: false, removeAdditional: false } },
    ...timeoutOptions({ requestTimeoutMs, headersTimeoutMs, idleTimeoutMs, keepAliveTimeoutMs }),
  });
  keepBusyConnections(app.server);
  // Graceful close: in-flight requests finish, and a keep-alive connection is closed as soon
  // as it goes idle (Node closes only the connections idle at the moment close() starts).
  app.addHook('preClose', (done) => {
    const timer = setInterval(() => app.server.closeIdleConnections?.(), 50);
    timer.unref();
    app.server.once('close', () => clearInterval(timer));
    done();
  });
  const store = await openStorage({ ...storageDefaults(), ...storage, dataDir, log: app.log, fsp: blobFs });
  app.addHook('onClose', async () => store.close());
  let summarize;
  if (readClipFile) {
    summarize = inThread(readClipFile, { maxFrames });
  } else {
    const pool = parsePool({
      workers: Math.max(1, parseWorkers),
      timeoutMs: parseTimeoutMs,
      memoryMb: parseMemoryMb,
      maxFrames,
      log: app.log,
    });
    app.addHook('onClose', () => pool.close());
    summarize = pool.summarize;
  }
  app.decorate('store', store);

  installSecurityHeaders(app);
  installErrorHandlers(app, { maxUploadMb });

  if (writeRateLimit) {
    // One shared per-IP budget for every write (POST, PUT, PATCH, DELETE); reads are free.
    await app.register(rateLimit, {
      global: true,
      max: writeRateLimit.max,
      timeWindow: writeRateLimit.timeWindowMs,
      allowList: (request) => !WRITE_METHODS.has(request.method),
      // The studio store counts for all its processes at once (storage/pg-rate-limit.js); when
      // PostgreSQL is down the write fails with 503 on its own, so the count is not needed then.
      ...(store.rateLimitStore && { store: store.rateLimitStore, skipOnError: true }),
      errorResponseBuilder: (request, context) =>
        new ApiError(429, 'rate_limited', `Too many writes from this address; retry in ${context.after}.`),
    });
  }

  await app.register(multipart, { throwFileSizeLimit: true });

  const ctx = {
    store,
    summarize,
    maxUploadBytes,
    maxUploadMb,
    maxFrames,
    version: VERSION,
    staticDir,
    maxUploadsPerClient,
  };
  healthRoutes(app, ctx);
  clipRoutes(app, ctx);
  shareRoutes(app, ctx);
  await staticRoutes(app, ctx);
  return app;
}

const STORAGE_KEYS = [
  'databaseUrl',
  'databaseSchema',
  'databasePoolMax',
  's3Endpoint',
  's3Bucket',
  's3Region',
  's3Prefix',
  'orphanGraceMs',
  'sweepIntervalMs',
];
const storageDefaults = () => Object.fromEntries(STORAGE_KEYS.map((k) => [k, DEFAULTS[k]]));

export { REPO_ROOT, VERSION };

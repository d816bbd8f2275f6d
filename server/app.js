// buildApp(): the whole server as a Fastify instance that is not listening yet (tests use it).
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import Fastify from 'fastify';
import multipart from '@fastify/multipart';
import rateLimit from '@fastify/rate-limit';
import { installSecurityHeaders } from './headers.js';
import { installErrorHandlers, ApiError } from './errors.js';
import { openStore } from './storage/store.js';
import { loadClipReader } from './clip-reader.js';
import { DEFAULTS } from './settings.js';
import { timeoutOptions } from './timeouts.js';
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
 * @param {string} [opts.staticDir]        the built web app (build/web); missing -> 503 on /
 * @param {boolean|object} [opts.logger]   Fastify logger option
 * @param {{max:number,timeWindowMs:number}|false} [opts.writeRateLimit]  per-IP limit on POST/DELETE
 * @param {number} [opts.requestTimeoutMs] [opts.headersTimeoutMs] [opts.idleTimeoutMs] [opts.keepAliveTimeoutMs]
 * @param {number} [opts.maxUploadsPerClient]  concurrent uploads per client address
 * @param {Function} [opts.readClipFile]   override of core/formats/read-clip.js (tests only)
 * @param {object} [opts.blobFs]           the promises-fs clip and share bytes go through (tests only)
 */
export async function buildApp({
  dataDir,
  maxUploadMb = DEFAULTS.maxUploadMb,
  staticDir = null,
  logger = false,
  writeRateLimit = { max: DEFAULTS.writeRateLimitMax, timeWindowMs: DEFAULTS.writeRateLimitWindowMs },
  requestTimeoutMs = DEFAULTS.requestTimeoutMs,
  headersTimeoutMs = DEFAULTS.headersTimeoutMs,
  idleTimeoutMs = DEFAULTS.idleTimeoutMs,
  keepAliveTimeoutMs = DEFAULTS.keepAliveTimeoutMs,
  maxUploadsPerClient = DEFAULTS.maxUploadsPerClient,
  readClipFile = null,
  blobFs = undefined,
} = {}) {
  if (!dataDir) throw new Error('buildApp: dataDir is required');
  if (!(maxUploadMb > 0)) throw new Error('buildApp: maxUploadMb must be a positive number');
  fs.mkdirSync(dataDir, { recursive: true });
  const maxUploadBytes = Math.floor(maxUploadMb * 1024 * 1024);
  const reader = readClipFile || (await loadClipReader());

  const app = Fastify({
    logger,
    bodyLimit: 1024 * 1024, // JSON bodies; the share route raises it, uploads count their own bytes
    return503OnClosing: true,
    // Schemas check types as sent: no "42" for 42, and unknown properties are refused, not dropped.
    ajv: { customOptions: { coerceTypes: false, removeAdditional: false } },
    ...timeoutOptions({ requestTimeoutMs, headersTimeoutMs, idleTimeoutMs, keepAliveTimeoutMs }),
  });
  // Graceful close: in-flight requests finish, and a keep-alive connection is closed as soon
  // as it goes idle (Node closes only the connections idle at the moment close() starts).
  app.addHook('preClose', (done) => {
    const timer = setInterval(() => app.server.closeIdleConnections?.(), 50);
    timer.unref();
    app.server.once('close', () => clearInterval(timer));
    done();
  });
  const store = openStore(dataDir, app.log, { fsp: blobFs });
  app.addHook('onClose', async () => store.close());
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
      errorResponseBuilder: (request, context) =>
        new ApiError(429, 'rate_limited', `Too many writes from this address; retry in ${context.after}.`),
    });
  }

  await app.register(multipart, { throwFileSizeLimit: true });

  const ctx = { store, readClipFile: reader, maxUploadBytes, maxUploadMb, version: VERSION, staticDir, maxUploadsPerClient };
  healthRoutes(app, ctx);
  clipRoutes(app, ctx);
  shareRoutes(app, ctx);
  await staticRoutes(app, ctx);
  return app;
}

export { REPO_ROOT, VERSION };

#!/usr/bin/env node
// Entry point: `node server/main.js`. Environment: PORT (8080), HOST (0.0.0.0),
// DATA_DIR (<repo>/data), MAX_UPLOAD_MB (64), WRITE_RATE_LIMIT_MAX (300 per window),
// WRITE_RATE_LIMIT_WINDOW_MS (60000), LOG_LEVEL (warn). Serves <repo>/build/web.
import fs from 'node:fs';
import path from 'node:path';
import { buildApp, REPO_ROOT } from './app.js';

function numberFromEnv(name, fallback) {
  const raw = process.env[name];
  if (raw === undefined || raw === '') return fallback;
  const n = Number(raw);
  if (!Number.isFinite(n) || n < 0) {
    console.error(`${name} must be a non-negative number, got ${JSON.stringify(raw)}`);
    process.exit(2);
  }
  return n;
}

const port = numberFromEnv('PORT', 8080);
const host = process.env.HOST || '0.0.0.0';
const dataDir = path.resolve(process.env.DATA_DIR || path.join(REPO_ROOT, 'data'));
const maxUploadMb = numberFromEnv('MAX_UPLOAD_MB', 64);
const rateMax = numberFromEnv('WRITE_RATE_LIMIT_MAX', 300);
const staticDir = path.join(REPO_ROOT, 'build', 'web');

fs.mkdirSync(dataDir, { recursive: true });
const app = await buildApp({
  dataDir,
  maxUploadMb,
  staticDir,
  logger: { level: process.env.LOG_LEVEL || 'warn' }, // LOG_LEVEL=info logs every request
  writeRateLimit: rateMax > 0 ? { max: rateMax, timeWindowMs: numberFromEnv('WRITE_RATE_LIMIT_WINDOW_MS', 60_000) } : false,
});

let closing = false;
async function shutdown(signal) {
  if (closing) return;
  closing = true;
  app.log.info(`${signal}: closing`);
  const timer = setTimeout(() => process.exit(1), 10_000);
  timer.unref();
  try {
    await app.close();
    process.exit(0);
  } catch (err) {
    app.log.error({ err }, 'error while closing');
    process.exit(1);
  }
}
process.on('SIGTERM', () => shutdown('SIGTERM'));
process.on('SIGINT', () => shutdown('SIGINT'));

try {
  const address = await app.listen({ port, host });
  if (!fs.existsSync(path.join(staticDir, 'index.html'))) {
    app.log.warn(`${staticDir} has no built app: run \`npm run build\` (the API works meanwhile)`);
  }
  const shown = host === '0.0.0.0' || host === '::' ? address.replace(/\/\/[^:/]+|\/\/\[[^\]]+\]/, '//localhost') : address;
  console.log(`Duet server listening on ${shown} (data in ${dataDir})`);
} catch (err) {
  app.log.error({ err }, 'could not start');
  process.exit(1);
}

#!/usr/bin/env node
// Entry point: `node server/main.js`. The environment variables and their defaults are in
// settings.js (PORT, HOST, DATA_DIR, MAX_UPLOAD_MB, timeouts, ...). Serves <repo>/build/web.
import fs from 'node:fs';
import path from 'node:path';
import { buildApp, REPO_ROOT } from './app.js';
import { settingsFromEnv } from './settings.js';

let settings;
try {
  settings = settingsFromEnv(process.env);
} catch (err) {
  console.error(err.message);
  process.exit(2);
}
const { port, host, logLevel, writeRateLimitMax, writeRateLimitWindowMs, ...appSettings } = settings;
const dataDir = path.resolve(settings.dataDir || path.join(REPO_ROOT, 'data'));
const staticDir = path.join(REPO_ROOT, 'build', 'web');

fs.mkdirSync(dataDir, { recursive: true });
const app = await buildApp({
  ...appSettings,
  dataDir,
  staticDir,
  logger: { level: logLevel }, // LOG_LEVEL=info logs every request
  writeRateLimit: writeRateLimitMax > 0 ? { max: writeRateLimitMax, timeWindowMs: writeRateLimitWindowMs } : false,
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
  const shown =
    host === '0.0.0.0' || host === '::' ? address.replace(/\/\/[^:/]+|\/\/\[[^\]]+\]/, '//localhost') : address;
  console.log(`Duet server listening on ${shown} (data in ${dataDir})`);
} catch (err) {
  app.log.error({ err }, 'could not start');
  process.exit(1);
}

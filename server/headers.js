// Headers on every response: cross-origin isolation (needed for SharedArrayBuffer, i.e. the
// WASM solver's pthreads), a same-origin Content-Security-Policy, and cache rules for the app.
import path from 'node:path';

export const CSP = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "worker-src 'self' blob:",
  "img-src 'self' data: blob:",
  "style-src 'self' 'unsafe-inline'",
  "connect-src 'self'",
  "object-src 'none'",
  "base-uri 'self'",
  "form-action 'self'",
  "frame-ancestors 'none'",
].join('; ');

export const SECURITY_HEADERS = {
  'cross-origin-opener-policy': 'same-origin',
  'cross-origin-embedder-policy': 'require-corp',
  'cross-origin-resource-policy': 'same-origin',
  'content-security-policy': CSP,
  'x-content-type-options': 'nosniff',
  'referrer-policy': 'no-referrer',
};

export const IMMUTABLE = 'public, max-age=31536000, immutable';
export const NO_CACHE = 'no-cache';

// Vite's default output names: assets/<name>-<hash>.<ext>, the hash 8+ base64url characters.
const HASHED_ASSET = /^assets\/(?:.+\/)?[^/]+-[A-Za-z0-9_-]{8,}\.[A-Za-z0-9]+$/;

/** Cache-Control for a file of the built app, by its path relative to the app's root. */
export function cacheControlFor(relPath) {
  const p = relPath.split(path.sep).join('/').replace(/^\/+/, '');
  return HASHED_ASSET.test(p) ? IMMUTABLE : NO_CACHE;
}

export function installSecurityHeaders(app) {
  app.addHook('onSend', async (request, reply, payload) => {
    reply.headers(SECURITY_HEADERS);
    if (!reply.hasHeader('cache-control')) reply.header('cache-control', NO_CACHE);
    return payload;
  });
}

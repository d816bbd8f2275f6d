// Random identifiers and owner tokens, and how tokens are kept (only their hash).
import { randomBytes, createHash, timingSafeEqual } from 'node:crypto';

/** A base64url id with `bytes` random bytes (16 bytes = 128 bits, 22 characters). */
export function randomId(bytes = 16) {
  return randomBytes(bytes).toString('base64url');
}

/** A fresh owner token (256 random bits). Shown once to the uploader, never stored. */
export function newToken() {
  return randomBytes(32).toString('base64url');
}

export function sha256Hex(data) {
  return createHash('sha256').update(data).digest('hex');
}

/** Constant-time check of a presented token against a stored sha256 hex digest. */
export function tokenMatches(token, storedHashHex) {
  if (typeof token !== 'string' || token.length === 0 || token.length > 512) return false;
  const a = Buffer.from(sha256Hex(token), 'hex');
  const b = Buffer.from(String(storedHashHex), 'hex');
  return a.length === b.length && timingSafeEqual(a, b);
}

/** Ids the server hands out are base64url; anything else can be refused before a lookup. */
export function looksLikeId(s) {
  return typeof s === 'string' && /^[A-Za-z0-9_-]{16,64}$/.test(s);
}

/** The owner token a request presents: `Authorization: Bearer <t>` or the `altHeader` header. */
export function tokenFrom(headers, altHeader) {
  const auth = headers.authorization;
  if (typeof auth === 'string') {
    const m = /^Bearer\s+(\S+)\s*$/i.exec(auth);
    if (m) return m[1];
  }
  const t = headers[altHeader];
  return typeof t === 'string' && t.trim() ? t.trim() : null;
}

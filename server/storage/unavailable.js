// A store that cannot be reached (PostgreSQL or the object store down, restarting, timing out)
// is a 503 with a clear message, not a 500: the request may be retried, and the server needs
// no restart once the store is back (every request opens what it needs anew).
import { ApiError } from '../errors.js';

const NETWORK_CODES = new Set([
  'ECONNREFUSED',
  'ECONNRESET',
  'EPIPE',
  'ETIMEDOUT',
  'EHOSTUNREACH',
  'ENOTFOUND',
  'EAI_AGAIN',
  'ECONNABORTED',
  'UND_ERR_SOCKET',
  'ERR_STREAM_PREMATURE_CLOSE',
]);
// PostgreSQL SQLSTATEs of a server that is going away or not accepting connections yet.
const PG_DOWN = new Set(['57P01', '57P02', '57P03', '08000', '08001', '08003', '08006']);

export function isUnavailable(err) {
  if (!err || err instanceof ApiError) return false;
  if (NETWORK_CODES.has(err.code) || NETWORK_CODES.has(err.cause?.code) || PG_DOWN.has(err.code)) return true;
  const status = err.$metadata?.httpStatusCode;
  if (status >= 500) return true; // the object store answered but failed (e.g. its volume is down)
  return (
    ['TimeoutError', 'RequestTimeout', 'AbortError'].includes(err.name) ||
    /Connection terminated|connect ECONNREFUSED|socket hang up|timeout exceeded when trying to connect/i.test(
      String(err.message),
    )
  );
}

/** `err` as a 503 storage_unavailable when it says the store is unreachable, else unchanged. */
export function asUnavailable(err, what) {
  if (!isUnavailable(err)) return err;
  const e = new ApiError(
    503,
    'storage_unavailable',
    `The ${what} is not reachable right now (${err.code || err.name || 'error'}); nothing was changed. ` +
      'Try again shortly.',
  );
  e.cause = err;
  return e;
}

/** Wraps every function property of `obj` so a store outage rejects as a 503. */
export function guarded(obj, what) {
  const out = {};
  for (const [k, v] of Object.entries(obj)) {
    out[k] =
      typeof v !== 'function'
        ? v
        : async (...args) => {
            let value;
            try {
              value = await v(...args);
            } catch (err) {
              throw asUnavailable(err, what);
            }
            // A staged upload's methods (write, flush, commit, discard) answer for the store too.
            return k === 'stage' ? guarded(value, what) : value;
          };
  }
  return out;
}

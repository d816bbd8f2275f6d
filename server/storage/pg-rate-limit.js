// The write rate limit counted once per deployment: a store for @fastify/rate-limit whose
// counters live in PostgreSQL (table rate_limits, migration 3), so N server processes behind
// one address allow one budget per client, not N. One statement per request: it starts a new
// window when the last one is over, else adds one, and answers the count and the time left.
const INCR = `
INSERT INTO rate_limits AS r (key, count, window_start) VALUES ($1, 1, now())
ON CONFLICT (key) DO UPDATE SET
  count = CASE WHEN r.window_start + $2 * interval '1 millisecond' <= now() THEN 1 ELSE r.count + 1 END,
  window_start = CASE WHEN r.window_start + $2 * interval '1 millisecond' <= now() THEN now() ELSE r.window_start END
RETURNING count,
  GREATEST(0, EXTRACT(EPOCH FROM (window_start + $2 * interval '1 millisecond' - now())) * 1000)::int AS ttl`;
const READ = `SELECT count,
  GREATEST(0, EXTRACT(EPOCH FROM (window_start + $2 * interval '1 millisecond' - now())) * 1000)::int AS ttl
  FROM rate_limits WHERE key = $1 AND window_start + $2 * interval '1 millisecond' > now()`;

/** A store class for @fastify/rate-limit's `store` option, over `pool`. */
export function pgRateLimitStore(pool) {
  return class PgRateLimitStore {
    incr(key, cb, timeWindow) {
      pool.query(INCR, [key, timeWindow]).then(
        ({ rows: [r] }) => cb(null, { current: r.count, ttl: r.ttl }),
        (err) => cb(err),
      );
    }

    read(key, cb, timeWindow) {
      pool.query(READ, [key, timeWindow]).then(
        ({ rows: [r] }) => cb(null, r ? { current: r.count, ttl: r.ttl } : { current: 0, ttl: timeWindow }),
        (err) => cb(err),
      );
    }

    child() {
      return this; // one budget for every route, as with the in-memory store here
    }
  };
}

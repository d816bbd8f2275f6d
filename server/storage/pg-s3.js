// The studio store: metadata in PostgreSQL (pg.js), bytes in an S3-compatible bucket (s3.js),
// shared by any number of server processes. Same interface as store.js (described there).
//
// The embedded store's guarantees, across processes:
// - a row is written only after its bytes are durable (the routes commit, then insert);
// - bytes go only after their row (delete the row, then the object, under the sha's lock,
//   which is a PostgreSQL advisory lock here, so an upload of the same bytes through another
//   process never finds an object that is about to vanish);
// - what a crash leaves (a temp key, an object whose row was never written, an object whose
//   row went first) is removed by the sweep, at start and every SWEEP_INTERVAL_MS, once it is
//   older than ORPHAN_GRACE_MS: another process may be between its commit and its insert.
import { openPgMetadata } from './pg.js';
import { s3Client, ensureBucket, s3Bucket } from './s3.js';
import { TEMP_PREFIX } from './blobs.js';
import { guarded } from './unavailable.js';
import { pgRateLimitStore } from './pg-rate-limit.js';

export async function openPgS3Store({
  databaseUrl,
  databaseSchema,
  databasePoolMax,
  s3Endpoint,
  s3Bucket: bucket,
  s3Region,
  s3Prefix = '',
  orphanGraceMs,
  sweepIntervalMs,
  log = console,
}) {
  const meta = await openPgMetadata({ url: databaseUrl, schema: databaseSchema, poolMax: databasePoolMax, log });
  const client = s3Client({ endpoint: s3Endpoint, region: s3Region });
  try {
    await ensureBucket(client, bucket);
  } catch (err) {
    await meta.close();
    throw new Error(`object store ${s3Endpoint} bucket ${bucket}: ${err.name}: ${err.message}`, { cause: err });
  }
  const clips = s3Bucket(client, bucket, s3Prefix, 'clips');
  const shares = s3Bucket(client, bucket, s3Prefix, 'shares');
  const q = guarded(meta.q, 'database');

  /** Removes objects no row names (and stale temp keys) older than graceMs. Returns their keys. */
  async function sweep({ graceMs = orphanGraceMs } = {}) {
    const cutoff = Date.now() - graceMs;
    const removed = [];
    for (const [kind, bucketOf, referenced] of [
      ['clips', clips, () => q.allClipShas()],
      ['shares', shares, () => q.allShareFiles()],
    ]) {
      // Rows first, then the listing: an object listed but newer than the cutoff is skipped anyway.
      const refs = await referenced();
      for (const o of await bucketOf.listWithTimes()) {
        if (o.modified.getTime() > cutoff || refs.has(o.name)) continue;
        if (o.name.startsWith(TEMP_PREFIX) || kind === 'shares') {
          await bucketOf.remove(o.name);
          removed.push(`${kind}/${o.name}`);
          continue;
        }
        // An upload of these bytes may have found this object and be inserting its row now.
        await meta.withLock(o.name, async () => {
          if (await meta.q.shaInUse(o.name)) return;
          await bucketOf.remove(o.name);
          removed.push(`${kind}/${o.name}`);
        });
      }
    }
    if (removed.length) log.info?.({ removed }, `sweep removed ${removed.length} orphan object(s)`);
    return removed;
  }

  await sweep();
  const timer =
    sweepIntervalMs > 0
      ? setInterval(() => {
          sweep().catch((err) => log.warn?.({ err: err.message }, 'sweep failed; next try at the next interval'));
        }, sweepIntervalMs)
      : null;
  timer?.unref();

  return {
    kind: 'postgres+s3',
    q,
    clips: guarded(clips, 'object store'),
    shares: guarded(shares, 'object store'),
    withLock: meta.withLock,
    sweep,
    pool: meta.pool,
    rateLimitStore: pgRateLimitStore(meta.pool), // one write budget per client for every process
    close: async () => {
      if (timer) clearInterval(timer);
      client.destroy();
      await meta.close();
    },
  };
}

// The studio side of a batch: jobs on pg-boss (one per take, in JOBS_SCHEMA), results through
// the server's storage layer (rows in PostgreSQL, migration 2 of server/storage/pg-migrations.js;
// BVH bytes content-addressed in the bucket under <S3_PREFIX>results/).
//
// Exactly one result per take: a job's id is derived from (batch, take), so enqueuing a batch
// again adds nothing; a result is a row keyed by (batch, take) inserted after its bytes, with
// ON CONFLICT DO NOTHING, so a job run twice (its first worker killed after storing, or taken
// for dead) still leaves one result, and the same bytes under the same keys.
import os from 'node:os';
import { createHash } from 'node:crypto';
import PgBoss from 'pg-boss';
import { openPgMetadata } from '../../server/storage/pg.js';
import { s3Client, ensureBucket, s3Bucket } from '../../server/storage/s3.js';

export const QUEUE = 'duet-retarget';

/** A stable job id (a name-based UUID) for one take of one batch. */
export function jobId(batch, take) {
  const h = createHash('sha256').update(`duet-batch\0${batch}\0${take}`).digest('hex');
  const v = ((parseInt(h[16], 16) & 0x3) | 0x8).toString(16);
  return `${h.slice(0, 8)}-${h.slice(8, 12)}-5${h.slice(13, 16)}-${v}${h.slice(17, 20)}-${h.slice(20, 32)}`;
}

export async function openQueue(settings, log = console) {
  const boss = new PgBoss({
    connectionString: settings.databaseUrl,
    schema: settings.jobsSchema,
    max: 4,
    maintenanceIntervalSeconds: settings.jobMaintenanceSeconds,
    monitorStateIntervalSeconds: 60,
  });
  boss.on('error', (err) => log.error(`duet: job queue: ${err.message}`));
  await boss.start();
  await boss.createQueue(QUEUE, { retryLimit: settings.jobRetryLimit, expireInSeconds: settings.jobExpireSeconds });
  return boss;
}

export async function openResults(settings, log = { info() {}, warn() {} }) {
  if (!settings.databaseUrl || !settings.s3Bucket || !settings.s3Endpoint) {
    throw new Error(
      'a queued batch needs DATABASE_URL, S3_ENDPOINT and S3_BUCKET ' + '(without DATABASE_URL it runs locally)',
    );
  }
  const meta = await openPgMetadata({ url: settings.databaseUrl, schema: settings.databaseSchema, poolMax: 3, log });
  const client = s3Client({ endpoint: settings.s3Endpoint, region: settings.s3Region });
  await ensureBucket(client, settings.s3Bucket);
  const bucket = s3Bucket(client, settings.s3Bucket, settings.s3Prefix, 'results');
  const sql = async (text, params) => (await meta.pool.query(text, params)).rows;

  return {
    /** Records the takes of a batch; returns the ones not recorded before. */
    async addTakes(batch, takes, args) {
      const added = [];
      for (const t of takes) {
        const rows = await sql(
          `INSERT INTO batch_takes (batch, take, files, args, queued_at) VALUES ($1,$2,$3,$4,$5)
          ON CONFLICT DO NOTHING RETURNING take`,
          [batch, t.take, JSON.stringify(t.files), JSON.stringify(args), new Date().toISOString()],
        );
        if (rows.length) added.push(t);
      }
      return added;
    },
    takes: (batch) => sql('SELECT take, files FROM batch_takes WHERE batch = $1 ORDER BY take', [batch]),
    /** Stores a take's result: bytes first, then the one row. False when the take had one already. */
    async save(batch, take, { files, report }) {
      const shas = {};
      for (const [name, bytes] of Object.entries(files)) {
        const sha = createHash('sha256').update(bytes).digest('hex');
        if (!(await bucket.has(sha))) await bucket.put(sha, bytes);
        shas[name] = sha;
      }
      const rows = await sql(
        `INSERT INTO batch_results (batch, take, files, report, worker, finished_at)
        VALUES ($1,$2,$3,$4,$5,$6) ON CONFLICT DO NOTHING RETURNING take`,
        [
          batch,
          take,
          JSON.stringify(shas),
          JSON.stringify(report),
          `${os.hostname()}:${process.pid}`,
          new Date().toISOString(),
        ],
      );
      return rows.length === 1;
    },
    results: (batch) =>
      sql('SELECT take, files, report, worker FROM batch_results WHERE batch = $1 ORDER BY take', [batch]),
    read: (sha) => bucket.read(sha),
    async close() {
      client.destroy();
      await meta.close();
    },
  };
}

// PostgreSQL + SeaweedFS together, as the studio store's tests and benchmark use them.
import { startPostgres } from './postgres.js';
import { startSeaweed } from './seaweed.js';

/** Returns { pg, s3, env (DATABASE_URL, S3_*, AWS_*), stop() }. */
export async function startStudioServices() {
  const pg = await startPostgres();
  let s3;
  try {
    s3 = await startSeaweed();
  } catch (err) {
    pg.stop();
    throw err;
  }
  return {
    pg,
    s3,
    env: { DATABASE_URL: pg.url, ...s3.env },
    async stop() {
      await s3.destroy();
      pg.stop();
    },
  };
}

// Server processes (`node server/main.js`) on the studio store the server-pg suite provides
// (DATABASE_URL, S3_* in the environment), each test file in its own schema and key prefix.
import { randomBytes } from 'node:crypto';
import pg from 'pg';
import { S3Client } from '@aws-sdk/client-s3';
export { startServer } from '../../tests/services/server-process.js';

if (!process.env.DATABASE_URL || !process.env.S3_ENDPOINT) {
  // Not a skip: these tests exist to run on the real components (scripts/test.mjs --only=server-pg).
  throw new Error('server/test-studio needs DATABASE_URL and S3_*: run `node scripts/test.mjs --only=server-pg`');
}

/** A fresh namespace: { DATABASE_SCHEMA, S3_PREFIX } for every process of one test. */
export function namespace() {
  const tag = randomBytes(6).toString('hex');
  return { DATABASE_SCHEMA: `s_${tag}`, S3_PREFIX: `${tag}/` };
}

/** Direct looks at the shared store of one namespace (rows and objects), as a checker. */
export function inspect(ns) {
  const pool = new pg.Pool({
    connectionString: process.env.DATABASE_URL,
    max: 2,
    options: `-c search_path=${ns.DATABASE_SCHEMA}`,
  });
  const s3 = new S3Client({ endpoint: process.env.S3_ENDPOINT, region: 'us-east-1', forcePathStyle: true });
  return {
    rowShas: async () => (await pool.query('SELECT sha256 FROM clips')).rows.map((r) => r.sha256),
    objects: async (kind = 'clips') => {
      const { ListObjectsV2Command } = await import('@aws-sdk/client-s3');
      const prefix = `${ns.S3_PREFIX}${kind}/`;
      const names = [];
      let token;
      do {
        const page = await s3.send(
          new ListObjectsV2Command({ Bucket: process.env.S3_BUCKET, Prefix: prefix, ContinuationToken: token }),
        );
        for (const o of page.Contents || []) names.push(o.Key.slice(prefix.length));
        token = page.IsTruncated ? page.NextContinuationToken : undefined;
      } while (token);
      return names.sort();
    },
    put: async (kind, name, body) => {
      const { PutObjectCommand } = await import('@aws-sdk/client-s3');
      await s3.send(
        new PutObjectCommand({ Bucket: process.env.S3_BUCKET, Key: `${ns.S3_PREFIX}${kind}/${name}`, Body: body }),
      );
    },
    close: async () => {
      s3.destroy();
      await pool.end();
    },
  };
}

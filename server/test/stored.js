// What the store holds, whichever store the suite runs on: the embedded one (files under the
// test's DATA_DIR) or, in the server-pg suite (DUET_TEST_STORE=pg-s3, with DATABASE_URL and
// S3_* set by scripts/test.mjs), PostgreSQL + the bucket. Each test's DATA_DIR names its own
// PostgreSQL schema and key prefix there, so test files stay as isolated as on disk, and a
// rebuild on the same DATA_DIR finds its data again.
import fs from 'node:fs';
import path from 'node:path';
import { createHash } from 'node:crypto';
import { S3Client, PutObjectCommand, GetObjectCommand } from '@aws-sdk/client-s3';

export const STUDIO = process.env.DUET_TEST_STORE === 'pg-s3';

const tag = (dataDir) => createHash('sha256').update(path.resolve(dataDir)).digest('hex').slice(0, 24);

/** buildApp options that put a DATA_DIR's data in the suite's store. */
export function storeOptions(dataDir) {
  if (!STUDIO) return {};
  return {
    databaseUrl: process.env.DATABASE_URL,
    databaseSchema: `t_${tag(dataDir)}`,
    databasePoolMax: 8,
    s3Endpoint: process.env.S3_ENDPOINT,
    s3Bucket: process.env.S3_BUCKET,
    s3Prefix: `${tag(dataDir)}/`,
    orphanGraceMs: 0, // one process per store here: whatever no row names at start is a leftover
    sweepIntervalMs: 0,
  };
}

let client;
const s3 = () =>
  (client ||= new S3Client({ endpoint: process.env.S3_ENDPOINT, region: 'us-east-1', forcePathStyle: true }));
const key = (dataDir, kind, name) => `${tag(dataDir)}/${kind}/${name}`;

/** Names stored under kind ('clips' | 'shares'), temp ones included, sorted. */
export async function blobNames(dataDir, kind) {
  if (!STUDIO) return fs.readdirSync(path.join(dataDir, kind)).sort();
  const { ListObjectsV2Command } = await import('@aws-sdk/client-s3');
  const names = [];
  let token;
  const prefix = `${tag(dataDir)}/${kind}/`;
  do {
    const page = await s3().send(
      new ListObjectsV2Command({ Bucket: process.env.S3_BUCKET, Prefix: prefix, ContinuationToken: token }),
    );
    for (const o of page.Contents || []) names.push(o.Key.slice(prefix.length));
    token = page.IsTruncated ? page.NextContinuationToken : undefined;
  } while (token);
  return names.sort();
}

export async function hasBlob(dataDir, kind, name) {
  return (await blobNames(dataDir, kind)).includes(name);
}

export async function readBlob(dataDir, kind, name) {
  if (!STUDIO) return fs.readFileSync(path.join(dataDir, kind, name));
  const out = await s3().send(new GetObjectCommand({ Bucket: process.env.S3_BUCKET, Key: key(dataDir, kind, name) }));
  return Buffer.from(await out.Body.transformToByteArray());
}

/** Stores bytes behind the server's back (what a crash leaves). */
export async function putBlob(dataDir, kind, name, bytes) {
  if (!STUDIO) return fs.writeFileSync(path.join(dataDir, kind, name), bytes);
  await s3().send(new PutObjectCommand({ Bucket: process.env.S3_BUCKET, Key: key(dataDir, kind, name), Body: bytes }));
}

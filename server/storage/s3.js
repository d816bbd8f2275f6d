// Bytes in an S3-compatible bucket (S3_ENDPOINT, S3_BUCKET; credentials and region from the
// standard AWS_* variables), with the interface of store.js's folder buckets. Keys:
//   <prefix>clips/<sha256>          clip bytes, content-addressed as on disk
//   <prefix>shares/<id>.f32         a share's result
//   <prefix><kind>/.tmp-<pid>-<hex> an upload being received (streamed there as it arrives)
// An upload streams into its temp key as a multipart upload (parts of PART_SIZE, at most
// QUEUE_SIZE in flight: bounded memory whatever the file's size); commit copies it to its
// content key and removes the temp key, so an object under a final key is always complete.
import { PassThrough } from 'node:stream';
import { once } from 'node:events';
import { randomBytes } from 'node:crypto';
import {
  S3Client,
  GetObjectCommand,
  HeadObjectCommand,
  DeleteObjectCommand,
  CopyObjectCommand,
  ListObjectsV2Command,
  CreateBucketCommand,
  HeadBucketCommand,
} from '@aws-sdk/client-s3';
import { Upload } from '@aws-sdk/lib-storage';
import { TEMP_PREFIX } from './blobs.js';

const PART_SIZE = 8 * 1024 * 1024;
const QUEUE_SIZE = 2;

export function s3Client({ endpoint, region = 'us-east-1', forcePathStyle = true }) {
  return new S3Client({
    endpoint,
    region,
    forcePathStyle, // SeaweedFS, MinIO and most self-hosted stores serve buckets by path
    maxAttempts: 2, // one retry; a store that is down must answer 503 promptly, not after minutes
    requestHandler: { connectionTimeout: 3000, requestTimeout: 30_000, throwOnRequestTimeout: true },
  });
}

/** Creates the bucket when it is missing (a fresh deployment or test). */
export async function ensureBucket(client, bucket) {
  try {
    await client.send(new HeadBucketCommand({ Bucket: bucket }));
  } catch (err) {
    if (err.$metadata?.httpStatusCode !== 404 && err.name !== 'NotFound') throw err;
    await client.send(new CreateBucketCommand({ Bucket: bucket })).catch((e) => {
      if (e.name !== 'BucketAlreadyOwnedByYou' && e.name !== 'BucketAlreadyExists') throw e;
    });
  }
}

const notFound = (err) =>
  err?.name === 'NoSuchKey' || err?.name === 'NotFound' || err?.$metadata?.httpStatusCode === 404;

/** One kind of blob ('clips', 'shares') in the bucket. */
export function s3Bucket(client, bucket, prefix, kind) {
  const base = `${prefix}${kind}/`;
  const keyOf = (name) => base + name;
  const del = (key) => client.send(new DeleteObjectCommand({ Bucket: bucket, Key: key }));

  function startUpload(key, body) {
    const up = new Upload({
      client,
      params: { Bucket: bucket, Key: key, Body: body },
      partSize: PART_SIZE,
      queueSize: QUEUE_SIZE,
      leavePartsOnError: false,
    });
    const done = up.done();
    done.catch(() => {}); // observed by whoever awaits it; never an unhandled rejection
    return { up, done };
  }

  async function listWithTimes() {
    const out = [];
    let token;
    do {
      const page = await client.send(
        new ListObjectsV2Command({ Bucket: bucket, Prefix: base, ContinuationToken: token }),
      );
      for (const o of page.Contents || []) out.push({ name: o.Key.slice(base.length), modified: o.LastModified });
      token = page.IsTruncated ? page.NextContinuationToken : undefined;
    } while (token);
    return out;
  }

  return {
    async stage() {
      const tempKey = keyOf(`${TEMP_PREFIX}${process.pid}-${randomBytes(8).toString('hex')}`);
      const pass = new PassThrough({ highWaterMark: 1024 * 1024 });
      const { up, done } = startUpload(tempKey, pass);
      let ended = false;
      // Closures, not methods: the store hands out wrapped copies of these (unavailable.js).
      const flush = async () => {
        if (!ended) {
          ended = true;
          pass.end();
        }
        await done;
      };
      return {
        key: tempKey,
        async write(chunk) {
          // Back-pressure: wait while the upload has not taken the last chunks (or fail with it).
          if (!pass.write(chunk)) await Promise.race([once(pass, 'drain'), done.then(() => {})]);
        },
        flush,
        async commit(name) {
          await flush();
          await client.send(
            new CopyObjectCommand({ Bucket: bucket, Key: keyOf(name), CopySource: encodeURI(`${bucket}/${tempKey}`) }),
          );
          await del(tempKey).catch(() => {}); // a leftover temp key is the sweep's
        },
        async discard() {
          ended = true;
          pass.destroy();
          await up.abort().catch(() => {});
          await done.catch(() => {});
          await del(tempKey).catch(() => {});
        },
      };
    },
    async put(name, bytes) {
      await startUpload(keyOf(name), bytes).done;
    },
    async has(name) {
      try {
        await client.send(new HeadObjectCommand({ Bucket: bucket, Key: keyOf(name) }));
        return true;
      } catch (err) {
        if (notFound(err)) return false;
        throw err;
      }
    },
    async read(name) {
      const out = await client.send(new GetObjectCommand({ Bucket: bucket, Key: keyOf(name) }));
      return Buffer.from(await out.Body.transformToByteArray());
    },
    async stream(name) {
      return (await client.send(new GetObjectCommand({ Bucket: bucket, Key: keyOf(name) }))).Body;
    },
    async remove(name) {
      await del(keyOf(name));
    },
    /** [{ name, modified: Date }] of every object of this kind, temp ones included. */
    listWithTimes,
    list: async () => (await listWithTimes()).map((o) => o.name).sort(),
  };
}

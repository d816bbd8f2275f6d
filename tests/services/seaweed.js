// A throw-away SeaweedFS (`weed server -s3`: master, volume, filer and S3 gateway in one
// process) for tests and benchmarks, on free 127.0.0.1 ports, data in a temp folder. The
// binary is built once per machine by scripts/build-weed.sh (scripts/setup.sh --test runs it);
// stop() and start() again keep the data, so a test can restart the store under a server.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { spawn, execFileSync } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { S3Client, PutObjectCommand, DeleteObjectCommand, CreateBucketCommand } from '@aws-sdk/client-s3';
import { freePortPair } from './ports.js';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
export const S3_CREDENTIALS = { accessKeyId: 'duet-test', secretAccessKey: 'duet-test-secret' };

/** The weed binary's path; builds it when missing (minutes, once per machine). */
export function weedBinary() {
  return execFileSync('bash', [path.join(root, 'scripts', 'build-weed.sh')], {
    encoding: 'utf8',
    stdio: ['ignore', 'pipe', 'inherit'],
  })
    .trim()
    .split('\n')
    .pop();
}

async function waitReady(endpoint, bucket, proc, timeoutMs) {
  const client = new S3Client({
    endpoint,
    region: 'us-east-1',
    forcePathStyle: true,
    credentials: S3_CREDENTIALS,
    maxAttempts: 1,
    requestHandler: { connectionTimeout: 1000, requestTimeout: 5000, throwOnRequestTimeout: true },
  });
  const t0 = Date.now();
  let last;
  try {
    while (Date.now() - t0 < timeoutMs) {
      if (proc.exitCode !== null) throw new Error(`weed exited with ${proc.exitCode}`);
      try {
        // Ready means a write goes through (a volume is allocated), not just a listening port.
        await client.send(new CreateBucketCommand({ Bucket: bucket })).catch((e) => {
          if (!/BucketAlreadyOwnedByYou|BucketAlreadyExists/.test(e.name)) throw e;
        });
        await client.send(new PutObjectCommand({ Bucket: bucket, Key: '.ready', Body: 'ok' }));
        await client.send(new DeleteObjectCommand({ Bucket: bucket, Key: '.ready' }));
        return;
      } catch (err) {
        last = err;
        await new Promise((r) => setTimeout(r, 300));
      }
    }
    throw new Error(`SeaweedFS not ready after ${timeoutMs} ms: ${last?.name}: ${last?.message}`);
  } finally {
    client.destroy();
  }
}

/** Starts SeaweedFS. Returns { endpoint, bucket, env, stop(), start(), dir }. */
export async function startSeaweed({ bucket = 'duet', timeoutMs = 90_000 } = {}) {
  const bin = weedBinary();
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'duet-weed-'));
  const config = path.join(dir, 's3.json');
  fs.writeFileSync(
    config,
    JSON.stringify({
      identities: [
        {
          name: 'duet',
          credentials: [
            {
              accessKey: S3_CREDENTIALS.accessKeyId,
              secretKey: S3_CREDENTIALS.secretAccessKey,
            },
          ],
          actions: ['Admin', 'Read', 'Write', 'List', 'Tagging'],
        },
      ],
    }),
  );
  const ports = [];
  while (ports.length < 4) ports.push(await freePortPair());
  const [master, volume, filer, s3] = ports;
  const endpoint = `http://127.0.0.1:${s3}`;
  let proc = null;
  const logFile = path.join(dir, 'weed.log');

  async function start() {
    fs.mkdirSync(path.join(dir, 'data'), { recursive: true });
    const log = fs.openSync(logFile, 'a');
    proc = spawn(
      bin,
      [
        'server',
        `-dir=${path.join(dir, 'data')}`,
        '-ip=127.0.0.1',
        '-ip.bind=127.0.0.1',
        `-master.port=${master}`,
        `-volume.port=${volume}`,
        `-filer.port=${filer}`,
        '-s3',
        `-s3.port=${s3}`,
        `-s3.config=${config}`,
        '-master.volumeSizeLimitMB=64',
        '-volume.max=50',
      ],
      { stdio: ['ignore', log, log] },
    );
    fs.closeSync(log);
    try {
      await waitReady(endpoint, bucket, proc, timeoutMs);
    } catch (err) {
      proc.kill('SIGKILL');
      const tail = fs.readFileSync(logFile, 'utf8').slice(-1500);
      throw new Error(`${err.message}\n--- weed.log ---\n${tail}`, { cause: err });
    }
  }

  async function stop({ keepData = true } = {}) {
    if (proc && proc.exitCode === null) {
      const exited = new Promise((r) => proc.once('exit', r));
      proc.kill('SIGTERM');
      const t = setTimeout(() => proc.kill('SIGKILL'), 10_000);
      await exited;
      clearTimeout(t);
    }
    proc = null;
    if (!keepData) fs.rmSync(dir, { recursive: true, force: true });
  }

  await start();
  return {
    endpoint,
    bucket,
    dir,
    // What a server process needs to use this store.
    env: {
      S3_ENDPOINT: endpoint,
      S3_BUCKET: bucket,
      AWS_REGION: 'us-east-1',
      AWS_ACCESS_KEY_ID: S3_CREDENTIALS.accessKeyId,
      AWS_SECRET_ACCESS_KEY: S3_CREDENTIALS.secretAccessKey,
    },
    start,
    stop: () => stop({ keepData: true }),
    destroy: () => stop({ keepData: false }),
  };
}

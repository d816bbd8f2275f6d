// duet worker: takes retarget jobs from the PostgreSQL job queue (queued by `duet batch`),
// solves each on the native engine and stores its result through the studio store. Killed
// mid-job, the job is retried by another worker once JOB_EXPIRE_SECONDS have passed; the
// result is stored once (see bin/batch/queue.js).
import { parseArgs } from './parse-args.js';
import { runTake } from '../batch/run-take.js';
import { settingsFromEnv } from '../../server/settings.js';

const HELP = `usage: duet worker
  Solves queued batch jobs until SIGTERM/SIGINT (finishes the job in hand first).
  Needs DATABASE_URL, S3_ENDPOINT, S3_BUCKET (and AWS_* credentials); JOB_* settings in server/README.md.`;

export async function workerCommand(args) {
  const o = parseArgs(args, { help: 'flag' });
  if (o.help) {
    console.log(HELP);
    return 0;
  }
  const settings = settingsFromEnv(process.env);
  if (!settings.databaseUrl) throw new Error('duet worker needs DATABASE_URL (the job queue lives in PostgreSQL)');
  const { openQueue, openResults, QUEUE } = await import('../batch/queue.js');
  const results = await openResults(settings);
  const boss = await openQueue(settings);
  await boss.work(QUEUE, { batchSize: 1, pollingIntervalSeconds: 1 }, async ([job]) => {
    const { batch, take, files, args: takeArgs } = job.data;
    console.log(`worker ${process.pid}: ${batch}/${take} started (job ${job.id})`);
    const r = await runTake(files, takeArgs);
    const fresh = await results.save(batch, take, r);
    console.log(`worker ${process.pid}: ${batch}/${take} done${fresh ? '' : ' (its result was stored already)'}`);
  });
  console.log(`worker ${process.pid}: waiting for jobs`);
  await new Promise((resolve) => {
    for (const sig of ['SIGTERM', 'SIGINT']) process.once(sig, resolve);
  });
  await boss.stop({ graceful: true, wait: true, timeout: 60_000 });
  await results.close();
  return 0;
}

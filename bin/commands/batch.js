// duet batch: one retarget job per take. With DATABASE_URL (and S3_*), the jobs go on the
// PostgreSQL job queue for `duet worker`s and the results into the studio store; without it,
// the same jobs run here on a pool of processes and the results go to --out.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { parseArgs, numberOption } from './parse-args.js';
import { findTakes, readRecipe, recipeArgs } from '../batch/takes.js';
import { runTake } from '../batch/run-take.js';
import { settingsFromEnv } from '../../server/settings.js';

const HELP = `usage: duet batch FOLDER|CLIP... --recipe recipe.json [--name NAME] [--out DIR] [--jobs N]
       duet batch --status [--name NAME] [--out DIR]
  FOLDER|CLIP...   the takes: clips named <subject>_<take>.bvh are grouped by take (the CMU pairs)
  --recipe FILE    JSON of duet retarget settings: { "scale": [1.1, 0.9], "lv0": 10, "balance": true, ... }
  --name NAME      the batch's name (default: batch); enqueuing the same name again adds only new takes
  --out DIR        without DATABASE_URL: where each take's BVH files and report.json go (DIR/<take>/)
  --jobs N         without DATABASE_URL: takes solved at once (default: the number of cores)
  --status         done / running / queued / failed for every take of the batch
With DATABASE_URL, S3_ENDPOINT and S3_BUCKET set, the jobs are queued for \`duet worker\`.`;

const SPEC = { recipe: 'v', name: 'v', out: 'v', jobs: 'v', status: 'flag', help: 'flag' };

export async function batchCommand(args) {
  const o = parseArgs(args, SPEC);
  if (o.help) {
    console.log(HELP);
    return 0;
  }
  const settings = settingsFromEnv(process.env);
  const name = o.name ?? 'batch';
  if (settings.databaseUrl) return o.status ? queuedStatus(settings, name) : enqueue(settings, name, o);
  if (!o.out) throw new Error('--out DIR is required without DATABASE_URL (the results are written there)');
  return o.status ? localStatus(o.out) : runLocally(o);
}

async function enqueue(settings, name, o) {
  if (!o.recipe || !o._.length) throw new Error('name the takes and --recipe FILE (duet batch --help)');
  const takes = findTakes(o._);
  const args = recipeArgs(readRecipe(o.recipe));
  const { openQueue, openResults, jobId, QUEUE } = await import('../batch/queue.js');
  const results = await openResults(settings);
  const boss = await openQueue(settings);
  try {
    const added = await results.addTakes(name, takes, args);
    for (const t of added) {
      // The id makes a second send of the same take a no-op (pg-boss returns null for it).
      await boss.send(QUEUE, { batch: name, take: t.take, files: t.files, args }, { id: jobId(name, t.take) });
    }
    const old = takes.length - added.length;
    console.log(
      `batch ${name}: queued ${added.length} take(s)${old ? `, ${old} already in the batch` : ''}; ` +
        `\`duet batch --status --name ${name}\` follows them`,
    );
    return 0;
  } finally {
    await boss.stop({ graceful: false, wait: true });
    await results.close();
  }
}

const STATE = {
  created: 'queued',
  retry: 'queued',
  active: 'running',
  completed: 'done',
  failed: 'failed',
  cancelled: 'failed',
};

async function queuedStatus(settings, name) {
  const { openQueue, openResults, jobId, QUEUE } = await import('../batch/queue.js');
  const results = await openResults(settings);
  const boss = await openQueue(settings);
  try {
    const done = new Set((await results.results(name)).map((r) => r.take));
    const takes = await results.takes(name);
    if (!takes.length) throw new Error(`no batch named ${name}`);
    const counts = {};
    for (const t of takes) {
      let state = 'done';
      if (!done.has(t.take)) {
        const job = await boss.getJobById(QUEUE, jobId(name, t.take), { includeArchive: true });
        state = job ? (STATE[job.state] ?? job.state) : 'lost';
        if (state === 'done') state = 'running'; // its job ended but the row is not there yet
        if (job?.state === 'failed') state += `: ${job.output?.message ?? 'error'}`;
      }
      console.log(`${t.take}\t${state}`);
      const key = state.split(':')[0];
      counts[key] = (counts[key] || 0) + 1;
    }
    console.log(
      `batch ${name}: ${Object.entries(counts)
        .map(([k, v]) => `${v} ${k}`)
        .join(', ')}`,
    );
    return 0;
  } finally {
    await boss.stop({ graceful: false, wait: true });
    await results.close();
  }
}

async function runLocally(o) {
  if (!o.recipe || !o._.length) throw new Error('name the takes and --recipe FILE (duet batch --help)');
  const takes = findTakes(o._);
  const args = recipeArgs(readRecipe(o.recipe));
  const jobs = o.jobs ? numberOption(o.jobs, 'jobs', { min: 1, max: 64, integer: true }) : os.availableParallelism();
  let next = 0;
  let failed = 0;
  const worker = async () => {
    while (next < takes.length) {
      const t = takes[next++];
      const dir = path.join(o.out, t.take);
      if (fs.existsSync(path.join(dir, 'report.json'))) continue; // done by an earlier run
      try {
        const r = await runTake(t.files, args);
        // Files first, the report last and by rename: a report means the take is complete.
        fs.mkdirSync(dir, { recursive: true });
        for (const [n, bytes] of Object.entries(r.files)) fs.writeFileSync(path.join(dir, n), bytes);
        fs.writeFileSync(path.join(dir, '.report.json'), JSON.stringify(r.report, null, 2));
        fs.renameSync(path.join(dir, '.report.json'), path.join(dir, 'report.json'));
        console.log(`${t.take}\tdone`);
      } catch (e) {
        failed++;
        console.log(`${t.take}\tfailed: ${e.message.split('\n')[0]}`);
      }
    }
  };
  await Promise.all(Array.from({ length: Math.min(jobs, takes.length) }, worker));
  return failed ? 1 : 0;
}

function localStatus(out) {
  const takes = fs.existsSync(out) ? fs.readdirSync(out).sort() : [];
  for (const t of takes) {
    console.log(`${t}\t${fs.existsSync(path.join(out, t, 'report.json')) ? 'done' : 'incomplete'}`);
  }
  return 0;
}

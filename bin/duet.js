#!/usr/bin/env node
// The duet command line: `duet retarget ...`, `duet map ...`, `duet info FILE...`, `duet batch ...`,
// `duet worker`. See README.md.
import { exitCodeOf } from './commands/errors.js';
import { retargetCommand } from './commands/retarget.js';
import { infoCommand } from './commands/info.js';
import { mapCommand } from './commands/map.js';
import { batchCommand } from './commands/batch.js';
import { workerCommand } from './commands/worker.js';

const USAGE = `usage: duet <command> [options]
commands:
  retarget A.bvh B.bvh --scale 1.1,0.9 --out DIR [options]   retarget an interaction (duet retarget --help)
           [--target C=RIG_FILE [--map C=mapping.json]]      ... onto a user's rig (GLB, glTF, FBX, BVH)
  map RIG_FILE --source A.bvh                               the joint mapping of a rig onto a capture, as JSON
  info FILE...                                              what a clip holds (characters, joints, frames, fps)
  batch FOLDER|CLIP... --recipe recipe.json [--status]      one retarget job per take (duet batch --help)
  worker                                                    solve queued batch jobs (needs DATABASE_URL)`;

// `duet ... | head` closes stdout early: that is the reader's choice, not an error.
process.stdout.on('error', (e) => {
  if (e.code === 'EPIPE') process.exit(0);
  throw e;
});

const [cmd, ...args] = process.argv.slice(2);
const commands = {
  retarget: retargetCommand,
  info: infoCommand,
  map: mapCommand,
  batch: batchCommand,
  worker: workerCommand,
};
if (!cmd || cmd === '--help' || cmd === '-h') {
  console.log(USAGE);
  process.exit(cmd ? 0 : 2);
}
if (!commands[cmd]) {
  console.error(`duet: unknown command '${cmd}'\n${USAGE}`);
  process.exit(2);
}
// an error that escapes the command (a worker's, a stream's) is still one line and exit 1
const fail = (e) => {
  console.error(`duet ${cmd}: ${e?.message ?? e}`);
  process.exit(exitCodeOf(e));
};
process.on('uncaughtException', fail);
process.on('unhandledRejection', fail);
try {
  process.exitCode = await commands[cmd](args);
} catch (e) {
  console.error(`duet ${cmd}: ${e?.message ?? e}`);
  process.exitCode = exitCodeOf(e);
}

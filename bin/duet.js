#!/usr/bin/env node
// The duet command line: `duet retarget ...`, `duet info FILE...`. See README.md.
import { retargetCommand } from './commands/retarget.js';
import { infoCommand } from './commands/info.js';
import { mapCommand } from './commands/map.js';

const USAGE = `usage: duet <command> [options]
commands:
  retarget A.bvh B.bvh --scale 1.1,0.9 --out DIR [options]   retarget an interaction (duet retarget --help)
           [--target C=RIG_FILE [--map C=mapping.json]]      ... onto a user's rig (GLB, glTF, FBX, BVH)
  map RIG_FILE --source A.bvh                               the joint mapping of a rig onto a capture, as JSON
  info FILE...                                              what a clip holds (characters, joints, frames, fps)`;

// `duet ... | head` closes stdout early: that is the reader's choice, not an error.
process.stdout.on('error', (e) => { if (e.code === 'EPIPE') process.exit(0); throw e; });

const [cmd, ...args] = process.argv.slice(2);
const commands = { retarget: retargetCommand, info: infoCommand, map: mapCommand };
if (!cmd || cmd === '--help' || cmd === '-h') {
  console.log(USAGE);
  process.exit(cmd ? 0 : 2);
}
if (!commands[cmd]) {
  console.error(`duet: unknown command '${cmd}'\n${USAGE}`);
  process.exit(2);
}
try {
  process.exitCode = await commands[cmd](args);
} catch (e) {
  console.error(`duet ${cmd}: ${e.message}`);
  process.exitCode = 1;
}

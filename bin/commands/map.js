// duet map FILE --source A.bvh [--character C]: the automatic joint mapping of a rig onto a
// capture character, as the JSON `duet retarget --map C=mapping.json` reads, with each joint's
// reason (the name or topology rule that matched, or why it follows its parent).
import path from 'node:path';
import { autoMap } from '../../core/rig/mapping.js';
import { parseArgs } from './parse-args.js';
import { characterIndex, loadRig } from './rig-targets.js';
import { loadScene } from './retarget.js';

const HELP = `usage: duet map RIG_FILE --source CLIP [--character C] [--take T]
  prints the joint mapping of the rig (.glb, .gltf, .fbx, .bvh) onto character C of CLIP (default 0) as JSON`;

export async function mapCommand(args) {
  const o = parseArgs(args, { source: 'v', character: 'v', take: 'v', help: 'flag' });
  if (o.help) {
    console.log(HELP);
    return 0;
  }
  if (o._.length !== 1) throw new Error(`name one rig file\n${HELP}`);
  if (!o.source) throw new Error('--source CLIP is required (the capture the rig will be driven by)');
  const take = o.take === undefined ? {} : { take: /^\d+$/.test(o.take) ? Number(o.take) : o.take };
  const scene = await loadScene([o.source], take);
  const c = characterIndex(o.character ?? '0', scene.characters, '--character');
  const file = o._[0];
  const rig = await loadRig(file);
  let mapping;
  try {
    mapping = autoMap(scene.characters[c], rig);
  } catch (e) {
    throw new Error(`${path.basename(file)}: ${e.message}`, { cause: e });
  }
  console.log(JSON.stringify(mapping, null, 2));
  return 0;
}

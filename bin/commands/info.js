// duet info FILE...: one line per character of each clip.
import fs from 'node:fs';
import path from 'node:path';
import { readClipFile } from '../../core/formats/read-clip.js';

export async function infoCommand(files) {
  if (!files.length) throw new Error('name at least one clip file');
  for (const file of files) {
    const scene = await readClipFile(fs.readFileSync(file), path.basename(file));
    if (scene.takes) console.log(`${file}: takes ${scene.takes.map((t, i) => `${i}: ${t}${t === scene.take ? ' (read)' : ''}`).join(', ')}`);
    for (const c of scene.characters) {
      console.log(`${file}: ${c.name}: ${c.joints.length} joints, ${c.frameCount} frames at ${(1 / c.frameTime).toFixed(2)} fps, ${c.unitMeters} m per unit${c.restFrame ? ', rest frame left out' : ''}`);
    }
  }
  return 0;
}

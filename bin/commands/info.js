// duet info FILE...: one line per character of each clip.
import { endSiteCount, jointCount } from '../../core/scene/scene.js';
import { readClipArg } from './inputs.js';
import { UsageError } from './errors.js';

export async function infoCommand(files) {
  if (!files.length) throw new UsageError('name at least one clip file');
  for (const file of files) {
    const scene = await readClipArg(file);
    if (scene.takes) {
      const takes = scene.takes.map((t, i) => `${i}: ${t}${t === scene.take ? ' (read)' : ''}`);
      console.log(`${file}: takes ${takes.join(', ')}`);
    }
    for (const c of scene.characters) {
      console.log(
        `${file}: ${c.name}: ${jointCount(c)} joints, ${endSiteCount(c)} end sites, ${c.frameCount} frames ` +
          `at ${(1 / c.frameTime).toFixed(2)} fps, ${c.unitMeters} m per unit` +
          `${c.restFrame ? ', rest frame left out' : ''}`,
      );
    }
  }
  return 0;
}

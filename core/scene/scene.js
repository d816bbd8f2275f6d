// A Scene: characters sharing one world frame and one timeline (see README.md).
import { resampleCharacter } from './resample.js';

/**
 * makeScene(characters, { fps }) -> Scene. The timeline runs at fps when given, else at the
 * highest of the characters' rates (so no character loses frames); a character at another
 * rate is resampled onto it (core/scene/resample.js) and listed in scene.resampled as
 * { index, name, fromFps, toFps }. frameCount is the shortest character's, so every frame
 * has every character.
 */
export function makeScene(characters, { fps } = {}) {
  if (!characters.length) throw new Error('a scene needs at least one character');
  const rates = characters.map((c) => snapFrameRate(1 / c.frameTime));
  const rate = fps ?? Math.max(...rates);
  const resampled = [];
  const chars = characters.map((c, index) => {
    if (Math.abs(rates[index] - rate) <= 1e-4 * rate) return c;
    resampled.push({ index, name: c.name, fromFps: rates[index], toFps: rate });
    return resampleCharacter(c, rate);
  });
  const frameCount = Math.min(...chars.map((c) => c.frameCount));
  return { fps: rate, frameCount, characters: chars, resampled };
}

/** Renames characters in place so no two share a name: a repeat of "A" becomes "A-2", "A-3", ... */
export function uniqueCharacterNames(characters) {
  const names = new Set();
  for (const c of characters) {
    let n = c.name,
      k = 2;
    while (names.has(n)) n = `${c.name}-${k++}`;
    c.name = n;
    names.add(n);
  }
  return characters;
}

/** Duration of the scene in seconds. */
export function sceneDuration(scene) {
  return scene.frameCount / scene.fps;
}

const COMMON_RATES = [24, 25, 30, 48, 50, 60, 90, 100, 120, 240];

/** A rate within 0.01% of a common one is that one: BVH's "Frame Time: .0083333" means 120 fps. */
export function snapFrameRate(fps) {
  for (const r of COMMON_RATES) if (Math.abs(fps - r) <= 1e-4 * r) return r;
  return fps;
}

/**
 * Joints of a character: those with channels' places in the hierarchy, End Sites not
 * counted (they are fixed tips, listed by endSiteCount). The one definition the CLI's info,
 * the server's clip metadata and the editor show.
 */
export function jointCount(character) {
  return character.joints.reduce((n, j) => n + (j.isEndSite ? 0 : 1), 0);
}

export function endSiteCount(character) {
  return character.joints.length - jointCount(character);
}

// A Scene: characters sharing one world frame and one timeline (see README.md).

/**
 * makeScene(characters, { fps }) -> Scene. The timeline runs at the first character's frame
 * rate unless fps is given; frameCount is the shortest character's, so every frame has every
 * character.
 */
export function makeScene(characters, { fps } = {}) {
  if (!characters.length) throw new Error('a scene needs at least one character');
  const rate = fps ?? snapFrameRate(1 / characters[0].frameTime);
  const frameCount = Math.min(...characters.map((c) => c.frameCount));
  return { fps: rate, frameCount, characters };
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

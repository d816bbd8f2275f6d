// A Scene: characters sharing one world frame and one timeline (see README.md).

/**
 * makeScene(characters, { fps }) -> Scene. The timeline runs at the first character's frame
 * rate unless fps is given; frameCount is the shortest character's, so every frame has every
 * character.
 */
export function makeScene(characters, { fps } = {}) {
  if (!characters.length) throw new Error('a scene needs at least one character');
  const rate = fps ?? 1 / characters[0].frameTime;
  const frameCount = Math.min(...characters.map((c) => c.frameCount));
  return { fps: rate, frameCount, characters };
}

/** Duration of the scene in seconds. */
export function sceneDuration(scene) {
  return scene.frameCount / scene.fps;
}

// Clips + the document's units and time offsets -> the Scene the solver and viewer use.
// A positive offset delays a character by that many of its frames (its first frame is held),
// a negative one starts it later in its clip. Names are not applied here (renaming must not
// re-solve); they are display and export data. No React here.
import { makeScene } from '../../../core/scene/scene.js';

function shiftMotion(ch, offset) {
  if (!offset) return ch;
  const C = ch.channelCount;
  const frames = Math.max(1, ch.frameCount + offset);
  const motion = new Float64Array(frames * C);
  for (let f = 0; f < frames; f++) {
    const src = Math.min(ch.frameCount - 1, Math.max(0, f - offset));
    motion.set(ch.motion.subarray(src * C, (src + 1) * C), f * C);
  }
  return { ...ch, motion, frameCount: frames };
}

/** editedScene(characters (from the files), docCharacters) -> Scene */
export function editedScene(characters, docCharacters) {
  const chars = characters.map((ch, i) => {
    const d = docCharacters?.[i];
    if (!d) return ch;
    const unitMeters = d.unitMeters > 0 ? d.unitMeters : ch.unitMeters;
    return shiftMotion({ ...ch, unitMeters }, d.offset | 0);
  });
  return makeScene(chars);
}

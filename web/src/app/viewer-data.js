// Adapts the Scene model to the plain arrays the viewer draws (the viewer never sees a Scene).
import { characterPositionsMeters } from '../../../core/scene/fk.js';
import { characterColor } from './colors.js';

/** Scene -> [{ name, color, jointNames, parents, frames (metres), frameCount }]. */
export function viewerCharacters(scene) {
  return scene.characters.map((ch, i) => ({
    name: ch.name,
    color: characterColor(i),
    jointNames: ch.joints.map((j) => j.name),
    parents: Int32Array.from(ch.joints, (j) => j.parent),
    frames: characterPositionsMeters(ch),
    frameCount: ch.frameCount,
  }));
}

// A reader's error in plain words first, the technical line after: "This file is not a BVH
// motion file." above "notes.bvh:1: expected HIERARCHY, found 'notes'". The technical line is
// the reader's message as it is (file, line, what was expected).
import { FRAME_LIMIT } from '../../../core/formats/limits.js';

const RULES = [
  [
    (e) => e?.truncated === true, // TruncatedMotionError
    (e) => `This file is cut off: ${e.intactFrames} of its ${e.frames} frames are whole.`,
  ],
  [(e) => e?.name === 'UnsupportedFormatError', () => 'Duet opens BVH and FBX motion files; this is neither.'],
  [(e) => /expected '?HIERARCHY|not a text BVH file/.test(e?.message), () => 'This file is not a BVH motion file.'],
  [(e) => /no skeleton/.test(e?.message), () => 'This file has no skeleton to retarget.'],
  [(e) => /no animation|no frames/.test(e?.message), () => 'This file has a skeleton but no motion.'],
  [
    (e) => e?.message?.includes(`(the ${FRAME_LIMIT.env} setting)`),
    () => 'This take has more frames than this Duet is set to accept.',
  ],
  [(e) => /more than the limits?|the limit\b/.test(e?.message), () => 'This file is larger than Duet accepts.'],
  [(e) => /is not supported/.test(e?.message), () => "This file's version is not one Duet can read."],
  [(e) => /damaged/.test(e?.message), () => 'This file looks damaged.'],
];

/** error (a reader's) -> { plain, detail }: plain words for anyone, then the reader's message. */
export function errorWords(error, fileName = '') {
  const detail = String(error?.message ?? error);
  const rule = RULES.find(([match]) => match(error));
  const plain = rule ? rule[1](error) : 'This file could not be read.';
  return { plain: fileName ? `${fileName}: ${plain}` : plain, detail };
}

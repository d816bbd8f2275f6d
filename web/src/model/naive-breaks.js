// Where the naive retarget breaks the interaction, frame by frame, for the timeline: a contact
// drifts (the frame's contact error, core/rig/measures.js, over CONTACT_MM), a planted foot
// slides (over SLIDE_MM from where its plant started) or the bodies overlap (capsules deeper
// than the solver's penetration-frame threshold, so the overlap frames count as the report's
// naive penetrationFrames). The same per-frame measures run on the result, for comparison.
import {
  contactErrorPerFrameMm,
  footSlidePerFrameMm,
  penetrationPerFrameMm,
  PENETRATION_FRAME_MM,
} from '../../../core/rig/measures.js';

// contact and slide chosen on the demo take (CMU 22/23 #17 at 1.2 / 0.85): the result stays
// under them nearly everywhere, naive does not
export const BREAK_MM = Object.freeze({ contact: 25, slide: 20, overlap: PENETRATION_FRAME_MM });
export const BREAK_KINDS = Object.freeze([
  [
    'contact',
    'breaks a contact',
    `the distance between touching body parts drifts by more than ${BREAK_MM.contact} mm`,
  ],
  ['slide', 'slides a foot', `a planted foot slides more than ${BREAK_MM.slide} mm`],
  ['overlap', 'interpenetrates', `the bodies' capsules overlap by more than ${BREAK_MM.overlap} mm`],
]);

/** [true, true, false, true] -> [[0, 1], [3, 3]]: runs of frames that break. */
export function runsOf(flags) {
  const runs = [];
  let start = -1;
  flags.forEach((on, f) => {
    if (on && start < 0) start = f;
    if (!on && start >= 0) {
      runs.push([start, f - 1]);
      start = -1;
    }
  });
  if (start >= 0) runs.push([start, flags.length - 1]);
  return runs;
}

/**
 * breakFrames(input, positions, { plants, radii }) -> { contact, slide, overlap }: per kind the
 * frames (sorted) over its threshold. plants: the report's [vertex, first, last] (none: no
 * slide marks); radii: the solver's capsule radii at the run's scales.
 */
export function breakFrames(input, positions, { plants = [], radii = null } = {}) {
  const per = {
    contact: contactErrorPerFrameMm(input, positions),
    slide: footSlidePerFrameMm(input, positions, plants),
    overlap: penetrationPerFrameMm(input, positions, radii),
  };
  const out = {};
  for (const [kind] of BREAK_KINDS) {
    out[kind] = [];
    per[kind].forEach((mm, f) => {
      if (mm > BREAK_MM[kind]) out[kind].push(f);
    });
  }
  return out;
}

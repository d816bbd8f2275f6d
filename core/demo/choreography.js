// The choreography of the demo: a slow "sway and turn" partner dance, as pure functions of the
// score time t (seconds, 0..SCORE_SECONDS).
//
//   0.2 - 2.0 s  sway in place: weight to the couple's left, then right (two 0.9 s beats)
//   2.0 - 6.8 s  turn as a couple by 135 degrees about the centre: eight 0.6 s beats, on each
//                the unweighted feet (Lead's right + Follow's left, then the other pair) step
//   6.8 - 7.7 s  one last sway, then settle
//
// "Couple left" is the Lead's left, which is the Follow's right: both sway the same way in the
// world. W(t) in [-1, 1] is the weight side (+1: on the couple-left feet).

import { smootherstep, smoothstep } from './vec.js';

export const SCORE_SECONDS = 8;
export const TURN_DEGREES = 135;
export const START_HEADING = -TURN_DEGREES / 2; // Lead's yaw stays within +-67.5 degrees

function makeBeats() {
  const beats = [];
  let t = 0.2;
  const push = (dur, step) => {
    const side = beats.length % 2 === 0 ? 1 : -1;
    beats.push({ t0: t, dur, t1: t + dur, side, step });
    t += dur;
  };
  push(0.9, false);
  push(0.9, false);
  for (let k = 0; k < 8; k++) push(0.6, true);
  push(0.9, false);
  return beats;
}
export const BEATS = makeBeats();
const TURN_PER_STEP = TURN_DEGREES / BEATS.filter((b) => b.step).length;

/** Swing window inside a stepping beat, as fractions of the beat. */
export const SWING = [0.15, 0.85];

/** Weight side W(t): +1 on the couple-left feet, -1 on the couple-right feet, 0 centred. */
export function weightSide(t) {
  for (const b of BEATS) {
    if (t >= b.t0 && t < b.t1) return b.side * Math.sin((Math.PI * (t - b.t0)) / b.dur);
  }
  return 0;
}

/** Couple heading (the Lead's yaw, degrees) at time t: turns only during stepping beats. */
export function coupleHeading(t) {
  let h = START_HEADING;
  for (const b of BEATS) {
    if (!b.step) continue;
    h += TURN_PER_STEP * smoothstep((t - b.t0) / b.dur);
  }
  return h;
}

/**
 * Swing phases of one foot: the foot on couple side `coupleSide` (+1 couple-left) swings in
 * every stepping beat whose weight is on the other side. Each swing lands where the foot's
 * home will be at the end of the following beat (the body then turns over the planted foot).
 */
export function footSwings(coupleSide) {
  const swings = [];
  BEATS.forEach((b, k) => {
    if (!b.step || b.side !== -coupleSide) return;
    const next = BEATS[k + 1] ?? b;
    swings.push({ t0: b.t0 + SWING[0] * b.dur, t1: b.t0 + SWING[1] * b.dur, landAt: next.t1 });
  });
  return swings;
}

/**
 * Foot state at time t given the swings and home(t') -> { pos, yaw } (ankle on the ground):
 * { pos, yaw, swing: 0..1 or null, lift }.
 */
export function footState(t, swings, home) {
  let plant = home(0);
  for (const s of swings) {
    const target = home(s.landAt);
    if (t < s.t0) break;
    if (t < s.t1) {
      const u = (t - s.t0) / (s.t1 - s.t0);
      const e = smootherstep(u);
      return {
        pos: [
          plant.pos[0] + (target.pos[0] - plant.pos[0]) * e,
          plant.pos[1],
          plant.pos[2] + (target.pos[2] - plant.pos[2]) * e,
        ],
        yaw: plant.yaw + (target.yaw - plant.yaw) * e,
        swing: u,
      };
    }
    plant = target;
  }
  return { pos: plant.pos, yaw: plant.yaw, swing: null };
}

// Pinned contacts as the engine holds them (wasm/src/solver/terms/pin_contact_term.h): the distance a pin
// holds at each frame of its range, and how far a solved motion is from it. The CLI's report, the editor's
// pins panel and the tests read these. No DOM here.
// SPDX-License-Identifier: GPL-3.0-or-later
import { userScaleOf } from './naive-retarget.js';

/**
 * Targets::contactScale of vertex v (solver/targets.cpp): the mean over the bones that touch it of their
 * user scale (the character's scale times its segment's), or the character's scale when no bone does.
 */
export function contactScale(input, v, settings = {}) {
  let sum = 0,
    count = 0;
  for (const b of input.bones) {
    if (b.a !== v && b.b !== v) continue;
    sum += userScaleOf(b, settings);
    count++;
  }
  return count ? sum / count : (settings.scale?.[input.vertexCharacter[v]] ?? 1);
}

const distanceAt = (p, V, f, a, b) => {
  const i = (f * V + a) * 3,
    j = (f * V + b) * 3;
  return Math.hypot(p[i] - p[j], p[i + 1] - p[j + 1], p[i + 2] - p[j + 2]);
};

/** The distance pin { a, b, distance } holds at frame f (metres): its own, or the input's times the contact scale. */
export function pinDistance(input, pin, f, settings) {
  if (pin.distance > 0) return pin.distance;
  const s = 0.5 * (contactScale(input, pin.a, settings) + contactScale(input, pin.b, settings));
  return s * distanceAt(input.positions, input.vertices, f, pin.a, pin.b);
}

/**
 * How far `positions` (frames x vertices x 3, the solved motion) keep pin { a, b, from, to } at its distance
 * over from..to: { meanMm, maxMm, frames } of | |x_a - x_b| - l(f) |.
 */
export function pinDistanceError(input, positions, pin, settings) {
  let sum = 0,
    max = 0,
    frames = 0;
  const last = Math.min(pin.to, input.frames - 1);
  for (let f = Math.max(0, pin.from); f <= last; f++) {
    const e = Math.abs(distanceAt(positions, input.vertices, f, pin.a, pin.b) - pinDistance(input, pin, f, settings));
    sum += e;
    max = Math.max(max, e);
    frames++;
  }
  return { meanMm: frames ? (1000 * sum) / frames : 0, maxMm: 1000 * max, frames };
}

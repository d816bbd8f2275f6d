// A solver input of any length made from a real take by playing it forward, then backward,
// and so on (ping-pong): continuous at every turn, real motion everywhere. For benchmarks of
// how cost grows with clip length; never used for quality figures.
export function pingPongInput(input, frames) {
  const V3 = input.vertices * 3;
  const F = input.frames;
  const positions = new Float64Array(frames * V3);
  const frameMap = [];
  for (let i = 0; i < frames; i++) {
    const period = 2 * (F - 1);
    const k = i % period;
    const src = k < F ? k : period - k;
    positions.set(input.positions.subarray(src * V3, (src + 1) * V3), i * V3);
    frameMap.push(input.frameMap[src]);
  }
  return { ...input, frames, positions, frameMap };
}

// The paper's Figure 3 as an SVG: reconstruction error (log scale) against keyframe count,
// Frame Decimation solid, Curve Simplification dashed, one colour per take.
import { axesEnd, el, gridY, legendBar, polyline, svgStart } from './svg.js';

const COLOURS = ['#e4572e', '#17bebb', '#ffc914', '#76b041', '#8e6c8a', '#2e86ab'];

export function figure3Svg(curves, { width = 720, height = 420 } = {}) {
  const pad = { l: 70, r: 20, t: 30, b: 50 };
  const all = curves.flatMap((c) => [...c.fd, ...c.cs]).filter((p) => p.error > 0);
  const xMax = Math.max(...all.map((p) => p.count));
  const xMin = Math.min(...all.map((p) => p.count));
  const yLo = Math.log10(Math.min(...all.map((p) => p.error)));
  const yHi = Math.log10(Math.max(...all.map((p) => p.error)));
  const X = (v) => pad.l + ((v - xMin) / Math.max(1, xMax - xMin)) * (width - pad.l - pad.r);
  const Y = (e) => pad.t + (1 - (Math.log10(e) - yLo) / Math.max(1e-9, yHi - yLo)) * (height - pad.t - pad.b);
  const line = (pts, colour, dash) =>
    polyline(
      pts.filter((p) => p.error > 0).map((p) => [X(p.count), Y(p.error)]),
      colour,
      dash,
    );
  const title = 'Reconstruction error vs keyframes (FD solid, CS dashed)';
  let svg = svgStart({ width, height, fontSize: 12, title });
  for (let d = Math.ceil(yLo); d <= Math.floor(yHi); d++) svg += gridY(pad.l, width - pad.r, Y(10 ** d), `1e${d}`);
  for (let x = Math.ceil(xMin / 10) * 10; x <= xMax; x += 10)
    svg += el('text', { x: X(x), y: height - pad.b + 18, 'text-anchor': 'middle' }, x);
  svg += el('text', { x: width / 2, y: height - 10, 'text-anchor': 'middle' }, 'keyframes');
  const yTitle = { transform: `translate(16 ${height / 2}) rotate(-90)`, 'text-anchor': 'middle' };
  svg += el('text', yTitle, 'error (m^2, eq. 4)');
  curves.forEach((c, i) => {
    const col = COLOURS[i % COLOURS.length];
    svg += line(c.fd, col, false) + line(c.cs, col, true);
    svg += legendBar(width - pad.r - 170, pad.t + 8 + 16 * i, col, c.take);
  });
  return svg + axesEnd(pad, width, height);
}

// ms per frame against take length (log scale in length), one line per series: the curve of
// bench/long-takes.mjs. A flat line is cost linear in length.
import { axesEnd, el, gridY, legendBar, polyline, svgStart } from './svg.js';

const COLOURS = ['#e4572e', '#17bebb', '#2e86ab', '#76b041'];

/** lengthPlotSvg([{ name, points: [[seconds, msPerFrame], ...] }]) -> SVG text. */
export function lengthPlotSvg(series, { width = 720, height = 400 } = {}) {
  const pad = { l: 70, r: 20, t: 30, b: 50 };
  const pts = series.flatMap((s) => s.points).filter(([x, y]) => x > 0 && y > 0);
  if (!pts.length) return `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}"/>\n`;
  const xLo = Math.log10(Math.min(...pts.map((p) => p[0]))),
    xHi = Math.log10(Math.max(...pts.map((p) => p[0])));
  const yHi = Math.max(...pts.map((p) => p[1])) * 1.15;
  const X = (s) => pad.l + ((Math.log10(s) - xLo) / Math.max(1e-9, xHi - xLo)) * (width - pad.l - pad.r);
  const Y = (v) => pad.t + (1 - v / yHi) * (height - pad.t - pad.b);
  let svg = svgStart({ width, height, fontSize: 12, title: 'Solve cost per frame against take length' });
  for (let k = 0; k <= 4; k++) {
    const v = (yHi * k) / 4;
    svg += gridY(pad.l, width - pad.r, Y(v), v.toFixed(2));
  }
  for (const s of [...new Set(pts.map((p) => p[0]))])
    svg += el('text', { x: X(s), y: height - pad.b + 18, 'text-anchor': 'middle' }, `${s} s`);
  svg += el('text', { x: width / 2, y: height - 10, 'text-anchor': 'middle' }, 'take length (log scale)');
  const yTitle = { transform: `translate(16 ${height / 2}) rotate(-90)`, 'text-anchor': 'middle' };
  svg += el('text', yTitle, 'ms per frame');
  series.forEach((s, i) => {
    const col = COLOURS[i % COLOURS.length];
    const p = s.points.filter(([x, y]) => x > 0 && y > 0);
    svg += polyline(
      p.map(([x, y]) => [X(x), Y(y)]),
      col,
    );
    for (const [x, y] of p) svg += el('circle', { cx: X(x).toFixed(1), cy: Y(y).toFixed(1), r: 3, fill: col });
    svg += legendBar(pad.l + 10, pad.t + 8 + 16 * i, col, s.name);
  });
  return svg + axesEnd(pad, width, height);
}

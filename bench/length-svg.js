// ms per frame against take length (log scale in length), one line per series: the curve of
// bench/long-takes.mjs. A flat line is cost linear in length.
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
  let svg = `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" font-family="sans-serif" font-size="12">`;
  svg += `<rect width="100%" height="100%" fill="white"/><text x="${width / 2}" y="18" text-anchor="middle" font-size="14">Solve cost per frame against take length</text>`;
  for (let k = 0; k <= 4; k++) {
    const v = (yHi * k) / 4;
    svg += `<line x1="${pad.l}" x2="${width - pad.r}" y1="${Y(v)}" y2="${Y(v)}" stroke="#ddd"/><text x="${pad.l - 6}" y="${Y(v) + 4}" text-anchor="end">${v.toFixed(2)}</text>`;
  }
  for (const s of [...new Set(pts.map((p) => p[0]))])
    svg += `<text x="${X(s)}" y="${height - pad.b + 18}" text-anchor="middle">${s} s</text>`;
  svg += `<text x="${width / 2}" y="${height - 10}" text-anchor="middle">take length (log scale)</text>`;
  svg += `<text transform="translate(16 ${height / 2}) rotate(-90)" text-anchor="middle">ms per frame</text>`;
  series.forEach((s, i) => {
    const col = COLOURS[i % COLOURS.length];
    const p = s.points.filter(([x, y]) => x > 0 && y > 0);
    svg += `<polyline fill="none" stroke="${col}" stroke-width="2" points="${p.map(([x, y]) => `${X(x).toFixed(1)},${Y(y).toFixed(1)}`).join(' ')}"/>`;
    for (const [x, y] of p) svg += `<circle cx="${X(x).toFixed(1)}" cy="${Y(y).toFixed(1)}" r="3" fill="${col}"/>`;
    svg += `<rect x="${pad.l + 10}" y="${pad.t + 8 + 16 * i}" width="12" height="3" fill="${col}"/><text x="${pad.l + 28}" y="${pad.t + 13 + 16 * i}">${s.name}</text>`;
  });
  return (
    svg +
    `<line x1="${pad.l}" y1="${height - pad.b}" x2="${width - pad.r}" y2="${height - pad.b}" stroke="black"/><line x1="${pad.l}" y1="${pad.t}" x2="${pad.l}" y2="${height - pad.b}" stroke="black"/></svg>\n`
  );
}

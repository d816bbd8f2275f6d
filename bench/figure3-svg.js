// The paper's Figure 3 as an SVG: reconstruction error (log scale) against keyframe count,
// Frame Decimation solid, Curve Simplification dashed, one colour per take.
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
    `<polyline fill="none" stroke="${colour}" stroke-width="2"${dash ? ' stroke-dasharray="6 4"' : ''} points="${pts
      .filter((p) => p.error > 0)
      .map((p) => `${X(p.count).toFixed(1)},${Y(p.error).toFixed(1)}`)
      .join(' ')}"/>`;
  let svg = `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" font-family="sans-serif" font-size="12">`;
  svg += `<rect width="100%" height="100%" fill="white"/><text x="${width / 2}" y="18" text-anchor="middle" font-size="14">Reconstruction error vs keyframes (FD solid, CS dashed)</text>`;
  for (let d = Math.ceil(yLo); d <= Math.floor(yHi); d++) {
    svg += `<line x1="${pad.l}" x2="${width - pad.r}" y1="${Y(10 ** d)}" y2="${Y(10 ** d)}" stroke="#ddd"/><text x="${pad.l - 6}" y="${Y(10 ** d) + 4}" text-anchor="end">1e${d}</text>`;
  }
  for (let x = Math.ceil(xMin / 10) * 10; x <= xMax; x += 10)
    svg += `<text x="${X(x)}" y="${height - pad.b + 18}" text-anchor="middle">${x}</text>`;
  svg += `<text x="${width / 2}" y="${height - 10}" text-anchor="middle">keyframes</text><text transform="translate(16 ${height / 2}) rotate(-90)" text-anchor="middle">error (m^2, eq. 4)</text>`;
  curves.forEach((c, i) => {
    const col = COLOURS[i % COLOURS.length];
    svg += line(c.fd, col, false) + line(c.cs, col, true);
    svg += `<rect x="${width - pad.r - 170}" y="${pad.t + 8 + 16 * i}" width="12" height="3" fill="${col}"/><text x="${width - pad.r - 152}" y="${pad.t + 13 + 16 * i}">${c.take}</text>`;
  });
  return (
    svg +
    `<line x1="${pad.l}" y1="${height - pad.b}" x2="${width - pad.r}" y2="${height - pad.b}" stroke="black"/><line x1="${pad.l}" y1="${pad.t}" x2="${pad.l}" y2="${height - pad.b}" stroke="black"/></svg>\n`
  );
}

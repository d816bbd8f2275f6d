// Equal time as an SVG, one panel per take: bone length error (log) against solve time (log).
// SP after each iteration is a line (local-global solid, Gauss-Newton dashed); each MR run is a
// point (local-global filled, Gauss-Newton open). A method wins at equal time where it lies
// lower at the same x.
const SP_COLOUR = '#2e86ab';
const MR_COLOUR = '#e4572e';

function panel(trace, x0, y0, w, h) {
  const pts = [...trace.sp.lg, ...trace.sp.gn, ...trace.mr].filter((p) => p.ms > 0 && p.boneErrorPct > 0);
  const lx = pts.map((p) => Math.log10(p.ms)),
    ly = pts.map((p) => Math.log10(p.boneErrorPct));
  const [xLo, xHi] = [Math.floor(Math.min(...lx)), Math.ceil(Math.max(...lx))];
  const [yLo, yHi] = [Math.min(...ly) - 0.05, Math.max(...ly) + 0.05];
  const pad = { l: 50, r: 24, t: 24, b: 36 };
  const X = (ms) => x0 + pad.l + ((Math.log10(ms) - xLo) / Math.max(1e-9, xHi - xLo)) * (w - pad.l - pad.r);
  const Y = (e) => y0 + pad.t + (1 - (Math.log10(e) - yLo) / Math.max(1e-9, yHi - yLo)) * (h - pad.t - pad.b);
  let g = `<text x="${x0 + w / 2}" y="${y0 + 16}" text-anchor="middle" font-size="13">${trace.take}, +-${Math.round(trace.scaling * 100)} %</text>`;
  for (let d = xLo; d <= xHi; d++)
    g += `<line x1="${X(10 ** d)}" x2="${X(10 ** d)}" y1="${y0 + pad.t}" y2="${y0 + h - pad.b}" stroke="#ddd"/><text x="${X(10 ** d)}" y="${y0 + h - pad.b + 14}" text-anchor="middle">${d >= 3 ? `${10 ** (d - 3)} s` : `${10 ** d} ms`}</text>`;
  for (const e of [0.1, 0.2, 0.5, 1, 2, 5, 10]) {
    if (Math.log10(e) < yLo || Math.log10(e) > yHi) continue;
    g += `<line x1="${x0 + pad.l}" x2="${x0 + w - pad.r}" y1="${Y(e)}" y2="${Y(e)}" stroke="#eee"/><text x="${x0 + pad.l - 4}" y="${Y(e) + 4}" text-anchor="end">${e} %</text>`;
  }
  const line = (ps, dash) =>
    `<polyline fill="none" stroke="${SP_COLOUR}" stroke-width="2"${dash ? ' stroke-dasharray="6 4"' : ''} points="${ps
      .filter((p) => p.ms > 0)
      .map((p) => `${X(p.ms).toFixed(1)},${Y(p.boneErrorPct).toFixed(1)}`)
      .join(' ')}"/>`;
  g += line(trace.sp.lg, false) + line(trace.sp.gn, true);
  for (const p of trace.mr) {
    g += `<circle cx="${X(p.ms).toFixed(1)}" cy="${Y(p.boneErrorPct).toFixed(1)}" r="4" stroke="${MR_COLOUR}" stroke-width="2" fill="${p.solver === 'gn' ? 'white' : MR_COLOUR}"><title>${p.label}: ${p.boneErrorPct.toFixed(2)} % in ${p.ms.toFixed(0)} ms</title></circle>`;
  }
  return (
    g +
    `<rect x="${x0 + pad.l}" y="${y0 + pad.t}" width="${w - pad.l - pad.r}" height="${h - pad.t - pad.b}" fill="none" stroke="black"/>`
  );
}

export function equalTimeSvg(traces, { panelWidth = 420, panelHeight = 300 } = {}) {
  const cols = Math.min(2, Math.max(1, traces.length));
  const rows = Math.ceil(traces.length / cols);
  const width = Math.max(720, cols * panelWidth),
    height = rows * panelHeight + 60;
  let svg = `<svg xmlns="http://www.w3.org/2000/svg" width="${width}" height="${height}" font-family="sans-serif" font-size="11">`;
  svg += `<rect width="100%" height="100%" fill="white"/><text x="${width / 2}" y="18" text-anchor="middle" font-size="14">Bone length error against solve time, native, one thread</text>`;
  traces.forEach((t, i) => {
    svg += panel(t, (i % cols) * panelWidth, 26 + Math.floor(i / cols) * panelHeight, panelWidth, panelHeight);
  });
  const ly = height - 18;
  svg += `<line x1="20" x2="50" y1="${ly}" y2="${ly}" stroke="${SP_COLOUR}" stroke-width="2"/><text x="56" y="${ly + 4}">SP per iteration, local-global</text>`;
  svg += `<line x1="230" x2="260" y1="${ly}" y2="${ly}" stroke="${SP_COLOUR}" stroke-width="2" stroke-dasharray="6 4"/><text x="266" y="${ly + 4}">SP, Gauss-Newton</text>`;
  svg += `<circle cx="400" cy="${ly}" r="4" fill="${MR_COLOUR}"/><text x="410" y="${ly + 4}">MR runs, local-global</text>`;
  svg += `<circle cx="560" cy="${ly}" r="4" fill="white" stroke="${MR_COLOUR}" stroke-width="2"/><text x="570" y="${ly + 4}">MR, Gauss-Newton</text>`;
  return svg + '</svg>\n';
}

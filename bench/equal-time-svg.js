// Equal time as an SVG, one panel per take: bone length error (log) against solve time (log).
// SP after each iteration is a line (local-global solid, Gauss-Newton dashed); each MR run is a
// point (local-global filled, Gauss-Newton open). A method wins at equal time where it lies
// lower at the same x.
import { el, gridY, polyline, svgStart } from './svg.js';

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
  const title = `${trace.take}, +-${Math.round(trace.scaling * 100)} %`;
  let g = el('text', { x: x0 + w / 2, y: y0 + 16, 'text-anchor': 'middle', 'font-size': 13 }, title);
  for (let d = xLo; d <= xHi; d++) {
    const x = X(10 ** d);
    g += el('line', { x1: x, x2: x, y1: y0 + pad.t, y2: y0 + h - pad.b, stroke: '#ddd' });
    const label = d >= 3 ? `${10 ** (d - 3)} s` : `${10 ** d} ms`;
    g += el('text', { x, y: y0 + h - pad.b + 14, 'text-anchor': 'middle' }, label);
  }
  for (const e of [0.1, 0.2, 0.5, 1, 2, 5, 10]) {
    if (Math.log10(e) < yLo || Math.log10(e) > yHi) continue;
    g += gridY(x0 + pad.l, x0 + w - pad.r, Y(e), `${e} %`, { stroke: '#eee', gap: 4 });
  }
  const line = (ps, dash) =>
    polyline(
      ps.filter((p) => p.ms > 0).map((p) => [X(p.ms), Y(p.boneErrorPct)]),
      SP_COLOUR,
      dash,
    );
  g += line(trace.sp.lg, false) + line(trace.sp.gn, true);
  for (const p of trace.mr) {
    const dot = { cx: X(p.ms).toFixed(1), cy: Y(p.boneErrorPct).toFixed(1), r: 4, stroke: MR_COLOUR };
    const fill = p.solver === 'gn' ? 'white' : MR_COLOUR;
    const tip = `${p.label}: ${p.boneErrorPct.toFixed(2)} % in ${p.ms.toFixed(0)} ms`;
    g += el('circle', { ...dot, 'stroke-width': 2, fill }, el('title', {}, tip));
  }
  const area = { x: x0 + pad.l, y: y0 + pad.t, width: w - pad.l - pad.r, height: h - pad.t - pad.b };
  return g + el('rect', { ...area, fill: 'none', stroke: 'black' });
}

export function equalTimeSvg(traces, { panelWidth = 420, panelHeight = 300 } = {}) {
  const cols = Math.min(2, Math.max(1, traces.length));
  const rows = Math.ceil(traces.length / cols);
  const width = Math.max(720, cols * panelWidth),
    height = rows * panelHeight + 60;
  const title = 'Bone length error against solve time, native, one thread';
  let svg = svgStart({ width, height, fontSize: 11, title });
  traces.forEach((t, i) => {
    svg += panel(t, (i % cols) * panelWidth, 26 + Math.floor(i / cols) * panelHeight, panelWidth, panelHeight);
  });
  const ly = height - 18;
  const legend = (mark, x, name) => mark + el('text', { x, y: ly + 4 }, name);
  const spLine = { y1: ly, y2: ly, stroke: SP_COLOUR, 'stroke-width': 2 };
  svg += legend(el('line', { x1: 20, x2: 50, ...spLine }), 56, 'SP per iteration, local-global');
  svg += legend(el('line', { x1: 230, x2: 260, ...spLine, 'stroke-dasharray': '6 4' }), 266, 'SP, Gauss-Newton');
  svg += legend(el('circle', { cx: 400, cy: ly, r: 4, fill: MR_COLOUR }), 410, 'MR runs, local-global');
  const open = { cx: 560, cy: ly, r: 4, fill: 'white', stroke: MR_COLOUR, 'stroke-width': 2 };
  svg += legend(el('circle', open), 570, 'MR, Gauss-Newton');
  return svg + '</svg>\n';
}

// A small SVG line plot: series [{ name, color, points: [[x, y], ...] }], axes with min/max
// ticks, a legend, and an optional vertical marker (the playhead). The lines are laid out once
// per series (memo): during playback only the marker moves.
import { useMemo } from 'react';
const W = 280,
  H = 120,
  L = 34,
  R = 6,
  T = 8,
  B = 18;

function fmt(v) {
  const a = Math.abs(v);
  if (a >= 100) return v.toFixed(0);
  if (a >= 1) return v.toFixed(1);
  if (a === 0) return '0';
  return v.toPrecision(2);
}

/** The plot's ranges and the polylines' point lists. */
function layout(series, logY) {
  const pts = series.flatMap((s) => s.points);
  if (!pts.length) return null;
  const ty = (y) => (logY ? Math.log10(Math.max(y, 1e-12)) : y);
  let x0 = Infinity,
    x1 = -Infinity,
    y0 = Infinity,
    y1 = -Infinity;
  for (const [x, y] of pts) {
    x0 = Math.min(x0, x);
    x1 = Math.max(x1, x);
    y0 = Math.min(y0, ty(y));
    y1 = Math.max(y1, ty(y));
  }
  if (!logY) y0 = Math.min(0, y0);
  if (x1 === x0) x1 = x0 + 1;
  if (y1 === y0) y1 = y0 + 1;
  const sx = (x) => L + ((x - x0) / (x1 - x0)) * (W - L - R);
  const sy = (y) => H - B - ((ty(y) - y0) / (y1 - y0)) * (H - T - B);
  const lines = series.map((s) => s.points.map(([x, y]) => `${sx(x).toFixed(1)},${sy(y).toFixed(1)}`).join(' '));
  return { x0, x1, y0, y1, sx, lines };
}

export function LinePlot({ title, series, xLabel, yLabel, marker = null, logY = false }) {
  const plot = useMemo(() => layout(series, logY), [series, logY]);
  if (!plot) return null;
  const { x0, x1, y0, y1, sx, lines } = plot;
  const yTick = (v) => (logY ? fmt(10 ** v) : fmt(v));
  return (
    <figure className="plot" aria-label={title}>
      <figcaption>{title}</figcaption>
      <svg viewBox={`0 0 ${W} ${H}`} role="img" aria-label={title}>
        <line x1={L} y1={H - B} x2={W - R} y2={H - B} className="axis" />
        <line x1={L} y1={T} x2={L} y2={H - B} className="axis" />
        <text x={L - 3} y={T + 8} className="tick" textAnchor="end">
          {yTick(y1)}
        </text>
        <text x={L - 3} y={H - B} className="tick" textAnchor="end">
          {yTick(y0)}
        </text>
        <text x={L} y={H - 4} className="tick">
          {fmt(x0)}
        </text>
        <text x={W - R} y={H - 4} className="tick" textAnchor="end">
          {fmt(x1)}
        </text>
        <text x={(L + W) / 2} y={H - 4} className="tick" textAnchor="middle">
          {xLabel}
        </text>
        <text
          x={4}
          y={T + 8}
          className="tick"
          transform={`rotate(-90 8 ${(T + H - B) / 2}) translate(${-(H - B - T) / 2 + 4} 0)`}
        >
          {yLabel}
        </text>
        {marker !== null && marker >= x0 && marker <= x1 && (
          <line x1={sx(marker)} x2={sx(marker)} y1={T} y2={H - B} className="marker" />
        )}
        {series.map((s, i) => (
          <polyline
            key={s.name}
            fill="none"
            stroke={s.color}
            strokeWidth="1.5"
            strokeDasharray={s.dashed ? '4 3' : undefined}
            points={lines[i]}
          />
        ))}
      </svg>
      <ul className="legend">
        {series.map((s) => (
          <li key={s.name}>
            <i style={{ background: s.color }} />
            {s.name}
          </li>
        ))}
      </ul>
    </figure>
  );
}

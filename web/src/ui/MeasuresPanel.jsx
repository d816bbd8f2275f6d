// The report's measures for the result beside the naive retarget (scaled bones, no
// interaction mesh), and three plots: bone error over time per character, reconstruction
// error against keyframe count (FD and CS), and bone error per iteration.
import { useMemo } from 'react';
import { LinePlot } from './LinePlot.jsx';
import { MetricRow } from './MetricRow.jsx';
import { METRIC_ROWS, REFERENCE_METRICS } from '../model/measures.js';

const ITER_COLORS = ['#ffd34d', '#7dd3fc', '#c4b5fd'];

// the table and the series are built once per result: during playback only the plot's marker moves
export function MeasuresPanel({ report, stale, perCharacter, names, colors, curve, iterations, frame, scale }) {
  const table = useMemo(() => (report ? <MetricsTable report={report} names={names} /> : null), [report, names]);
  const boneSeries = useMemo(
    () =>
      perCharacter
        ? perCharacter.map((arr, c) => ({
            name: names[c],
            color: colors[c],
            points: Array.from(arr, (y, x) => [x, y]),
          }))
        : null,
    [perCharacter, names, colors],
  );
  const curveSeries = useMemo(
    () =>
      curve
        ? [
            { name: 'FD', color: '#ffd34d', points: curve.counts.map((k, i) => [k, curve.fd[i]]) },
            { name: 'CS', color: '#7dd3fc', points: curve.counts.map((k, i) => [k, curve.cs[i]]), dashed: true },
          ]
        : null,
    [curve],
  );
  const iterationSeries = useMemo(
    () => (iterations ?? []).map((s, i) => ({ ...s, color: ITER_COLORS[i % ITER_COLORS.length] })),
    [iterations],
  );
  if (!report)
    return (
      <p className="dim" data-testid="measures-empty">
        Measures appear when a solve has finished.
      </p>
    );
  return (
    <div
      className={`measures${stale ? ' stale' : ''}`}
      data-testid="measures"
      data-stale={String(!!stale)}
      data-scale={scale?.join(',') ?? ''}
    >
      {table}
      {stale && <p className="dim">Re-solving; these are the last finished run's.</p>}
      {boneSeries && (
        <LinePlot title="Bone length error over time" xLabel="frame" yLabel="%" marker={frame} series={boneSeries} />
      )}
      {curveSeries && (
        <LinePlot title="Reconstruction error vs keyframes" xLabel="keyframes" yLabel="m²" logY series={curveSeries} />
      )}
      {iterationSeries.length > 0 && (
        <LinePlot title="Bone error per iteration" xLabel="iteration" yLabel="%" series={iterationSeries} />
      )}
    </div>
  );
}

function MetricsTable({ report, names }) {
  const m = report.metrics,
    n = report.naive;
  return (
    <table className="metrics">
      <thead>
        <tr>
          <th scope="col">Measure</th>
          <th scope="col">Result</th>
          <th scope="col">Naive</th>
          <th scope="col">vs naive</th>
        </tr>
      </thead>
      <tbody>
        {METRIC_ROWS.map(([key, label, unit, digits, help]) => (
          <MetricRow
            key={key}
            id={key}
            label={label}
            unit={unit}
            digits={digits}
            help={help}
            result={m?.[key]}
            naive={n?.[key]}
            reference={REFERENCE_METRICS.has(key)}
          />
        ))}
        {(m?.boneErrorPctPerCharacter ?? []).map((v, c) => (
          <MetricRow
            key={`c${c}`}
            id={`boneErrorPct:${c}`}
            label={`Bone error, ${names[c]}`}
            unit="%"
            digits={2}
            help={`how far ${names[c]}'s bone lengths stray from the scaled skeleton's`}
            result={v}
            naive={n?.boneErrorPctPerCharacter?.[c]}
          />
        ))}
      </tbody>
    </table>
  );
}

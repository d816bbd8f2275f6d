// The report's measures for the result beside the naive retarget (scaled bones, no
// interaction mesh), and three plots: bone error over time per character, reconstruction
// error against keyframe count (FD and CS), and bone error per iteration.
import { LinePlot } from './LinePlot.jsx';
import { MetricRow } from './MetricRow.jsx';
import { METRIC_ROWS, REFERENCE_METRICS } from '../model/measures.js';

const ITER_COLORS = ['#ffd34d', '#7dd3fc', '#c4b5fd'];

export function MeasuresPanel({ report, stale, perCharacter, names, colors, curve, iterations, frame, scale }) {
  if (!report) return <p className="dim" data-testid="measures-empty">Measures appear when a solve has finished.</p>;
  const m = report.metrics, n = report.naive;
  return (
    <div className={`measures${stale ? ' stale' : ''}`} data-testid="measures" data-stale={String(!!stale)} data-scale={scale?.join(',') ?? ''}>
      <table className="metrics">
        <thead><tr><th scope="col">Measure</th><th scope="col">Result</th><th scope="col">Naive</th><th scope="col">vs naive</th></tr></thead>
        <tbody>
          {METRIC_ROWS.map(([key, label, unit, digits, help]) => (
            <MetricRow key={key} id={key} label={label} unit={unit} digits={digits} help={help}
              result={m?.[key]} naive={n?.[key]} reference={REFERENCE_METRICS.has(key)} />
          ))}
          {(m?.boneErrorPctPerCharacter ?? []).map((v, c) => (
            <MetricRow key={`c${c}`} id={`boneErrorPct:${c}`} label={`Bone error, ${names[c]}`} unit="%" digits={2}
              help={`how far ${names[c]}'s bone lengths stray from the scaled skeleton's`}
              result={v} naive={n?.boneErrorPctPerCharacter?.[c]} />
          ))}
        </tbody>
      </table>
      {stale && <p className="dim">Re-solving; these are the last finished run's.</p>}
      {perCharacter && (
        <LinePlot title="Bone length error over time" xLabel="frame" yLabel="%" marker={frame}
          series={perCharacter.map((arr, c) => ({ name: names[c], color: colors[c], points: Array.from(arr, (y, x) => [x, y]) }))} />
      )}
      {curve && (
        <LinePlot title="Reconstruction error vs keyframes" xLabel="keyframes" yLabel="m²" logY
          series={[
            { name: 'FD', color: '#ffd34d', points: curve.counts.map((k, i) => [k, curve.fd[i]]) },
            { name: 'CS', color: '#7dd3fc', points: curve.counts.map((k, i) => [k, curve.cs[i]]), dashed: true },
          ]} />
      )}
      {iterations?.length > 0 && (
        <LinePlot title="Bone error per iteration" xLabel="iteration" yLabel="%"
          series={iterations.map((s, i) => ({ ...s, color: ITER_COLORS[i % ITER_COLORS.length] }))} />
      )}
    </div>
  );
}

// The report's measures for the result beside the naive retarget (scaled bones, no
// interaction mesh), and three plots: bone error over time per character, reconstruction
// error against keyframe count (FD and CS), and bone error per iteration.
import { LinePlot } from './LinePlot.jsx';
import { METRIC_ROWS } from '../app/measures.js';

const ITER_COLORS = ['#ffd34d', '#7dd3fc', '#c4b5fd'];

function value(v, digits) {
  return typeof v === 'number' && Number.isFinite(v) ? v.toFixed(digits) : '–';
}

export function MeasuresPanel({ report, stale, perCharacter, names, colors, curve, iterations, frame, scale }) {
  if (!report) return <p className="dim" data-testid="measures-empty">Measures appear when a solve has finished.</p>;
  const m = report.metrics, n = report.naive;
  return (
    <div className={`measures${stale ? ' stale' : ''}`} data-testid="measures" data-stale={String(!!stale)} data-scale={scale?.join(',') ?? ''}>
      <table className="metrics">
        <thead><tr><th scope="col">Measure</th><th scope="col">Result</th><th scope="col">Naive</th></tr></thead>
        <tbody>
          {METRIC_ROWS.map(([key, label, unit, digits]) => (
            <tr key={key} data-metric={key}>
              <th scope="row">{label}{unit && <span className="dim"> {unit}</span>}</th>
              <td>{value(m?.[key], digits)}</td>
              <td>{value(n?.[key], digits)}</td>
            </tr>
          ))}
          {(m?.boneErrorPctPerCharacter ?? []).map((v, c) => (
            <tr key={`c${c}`} data-metric={`boneErrorPct:${c}`}>
              <th scope="row">Bone error, {names[c]}<span className="dim"> %</span></th>
              <td>{value(v, 2)}</td>
              <td>{value(n?.boneErrorPctPerCharacter?.[c], 2)}</td>
            </tr>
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

// One row of the Measures table: the measure (with a tooltip and an accessible description of
// what it measures and that lower is better), the result and naive, and how the result
// compares: "better" / "worse" / "same" in words and a symbol, not only in colour.
import { useId } from 'react';

function value(v, digits) {
  return typeof v === 'number' && Number.isFinite(v) ? v.toFixed(digits) : '–';
}

/** Result vs naive at the shown precision: 'better' | 'worse' | 'same' | null (not comparable). */
export function compare(result, naive, digits) {
  if (![result, naive].every((v) => typeof v === 'number' && Number.isFinite(v))) return null;
  const r = Number(result.toFixed(digits)),
    n = Number(naive.toFixed(digits));
  return r < n ? 'better' : r > n ? 'worse' : 'same';
}

const VERDICT = { better: '▼ better', worse: '▲ worse', same: '= same' };

export function MetricRow({ id, label, unit, digits, help, result, naive, reference = false }) {
  const descId = useId();
  const verdict = reference ? null : compare(result, naive, digits);
  const tip = reference ? `${label} (${unit}): ${help}.` : `${label} (${unit}): ${help}. Lower is better.`;
  return (
    <tr data-metric={id} data-verdict={verdict ?? 'none'} className={verdict ? `verdict-${verdict}` : undefined}>
      <th scope="row" title={tip} aria-describedby={descId}>
        {label}
        <span className="dim"> {unit}</span>
        <span id={descId} className="visually-hidden">
          {tip}
        </span>
      </th>
      <td>{value(result, digits)}</td>
      <td>{value(naive, digits)}</td>
      <td className="verdict">{verdict ? VERDICT[verdict] : reference ? 'reference' : ''}</td>
    </tr>
  );
}

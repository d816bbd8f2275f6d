// A labelled range input with its value shown; the label is the accessible name.
import { useId } from 'react';

export function Slider({ label, value, min, max, step = 0.01, onChange, disabled, format = (v) => v.toFixed(2), className = '' }) {
  const id = useId();
  return (
    <div className={`slider ${className}`}>
      <label htmlFor={id}>{label}</label>
      <input id={id} type="range" min={min} max={max} step={step} value={value} disabled={disabled}
        onChange={(e) => onChange(Number(e.target.value))} aria-valuetext={format(value)} />
      <output htmlFor={id}>{format(value)}</output>
    </div>
  );
}

/** A labelled number field that commits on change. */
export function NumberField({ label, value, min, max, step = 1, onChange, disabled }) {
  const id = useId();
  return (
    <div className="number-field">
      <label htmlFor={id}>{label}</label>
      <input id={id} type="number" min={min} max={max} step={step} value={value} disabled={disabled}
        onChange={(e) => { const v = Number(e.target.value); if (e.target.value !== '' && Number.isFinite(v)) onChange(v); }} />
    </div>
  );
}

/** A labelled select. options: [[value, text], ...] */
export function Select({ label, value, options, onChange, disabled }) {
  const id = useId();
  return (
    <div className="number-field">
      <label htmlFor={id}>{label}</label>
      <select id={id} value={value} disabled={disabled} onChange={(e) => onChange(e.target.value)}>
        {options.map(([v, t]) => <option key={v} value={v}>{t}</option>)}
      </select>
    </div>
  );
}

// A labelled range input with a number field beside it, bound to the same value: typing a
// value commits on Enter or on leaving the field, clamped to the range (an empty or
// unreadable entry brings the old value back). The label is the slider's accessible name;
// the field is "<label> value".
import { useId, useState } from 'react';

const decimalsOf = (step) => (String(step).split('.')[1] ?? '').length;

export function Slider({
  label,
  value,
  min,
  max,
  step = 0.01,
  onChange,
  disabled,
  format = (v) => v.toFixed(2),
  className = '',
}) {
  const id = useId();
  const [draft, setDraft] = useState(null); // text while typing
  const commit = () => {
    if (draft === null) return;
    const v = Number(draft.trim());
    setDraft(null);
    if (draft.trim() === '' || !Number.isFinite(v)) return;
    const k = 10 ** decimalsOf(step);
    const clamped = Math.min(max, Math.max(min, Math.round(v * k) / k));
    if (clamped !== value) onChange(clamped);
  };
  return (
    <div className={`slider ${className}`}>
      <label htmlFor={id}>{label}</label>
      <input
        id={id}
        type="range"
        min={min}
        max={max}
        step={step}
        value={value}
        disabled={disabled}
        onChange={(e) => onChange(Number(e.target.value))}
        aria-valuetext={format(value)}
      />
      <input
        className="slider-value"
        type="number"
        min={min}
        max={max}
        step={step}
        aria-label={`${label} value`}
        disabled={disabled}
        title={`${min} to ${max}; Enter to apply`}
        value={draft ?? format(value)}
        onChange={(e) => setDraft(e.target.value)}
        onBlur={commit}
        onKeyDown={(e) => {
          if (e.key === 'Enter') {
            e.preventDefault();
            commit();
          } else if (e.key === 'Escape') setDraft(null);
        }}
      />
    </div>
  );
}

/** A one-line help under a field, its accessible description. */
function Hint({ id, children }) {
  return children ? (
    <span id={id} className="field-hint">
      {children}
    </span>
  ) : null;
}

/** A labelled number field that commits on change; hint: one line of help under it. */
export function NumberField({ label, value, min, max, step = 1, onChange, disabled, hint }) {
  const id = useId();
  return (
    <div className="number-field">
      <label htmlFor={id}>{label}</label>
      <input
        id={id}
        type="number"
        min={min}
        max={max}
        step={step}
        value={value}
        disabled={disabled}
        aria-describedby={hint ? `${id}-hint` : undefined}
        onChange={(e) => {
          const v = Number(e.target.value);
          if (e.target.value !== '' && Number.isFinite(v)) onChange(v);
        }}
      />
      <Hint id={`${id}-hint`}>{hint}</Hint>
    </div>
  );
}

/** A labelled select, the label above it so no option is cut short. options: [[value, text], ...] */
export function Select({ label, value, options, onChange, disabled, hint }) {
  const id = useId();
  return (
    <div className="number-field select-field">
      <label htmlFor={id}>{label}</label>
      <select
        id={id}
        value={value}
        disabled={disabled}
        onChange={(e) => onChange(e.target.value)}
        aria-describedby={hint ? `${id}-hint` : undefined}
      >
        {options.map(([v, t]) => (
          <option key={v} value={v}>
            {t}
          </option>
        ))}
      </select>
      <Hint id={`${id}-hint`}>{hint}</Hint>
    </div>
  );
}

// A labelled checkbox styled as a switch; the label is the accessible name.
import { useId } from 'react';

export function Toggle({ label, checked, onChange, disabled, hint }) {
  const id = useId();
  return (
    <div className="toggle">
      <input
        id={id}
        type="checkbox"
        checked={checked}
        disabled={disabled}
        onChange={(e) => onChange(e.target.checked)}
      />
      <label htmlFor={id}>{label}</label>
      {hint && <span className="toggle-hint">{hint}</span>}
    </div>
  );
}

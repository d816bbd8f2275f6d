// Naive vs solved in the view: show the result, the naive retarget (each performer scaled on its
// own, or its rotations copied onto its rig), or the result with the naive one as a ghost over it.
import { memo } from 'react';

export const COMPARE_MODES = [
  ['solved', 'Solved', 'The retargeted result'],
  ['naive', 'Naive', 'The naive retarget: each performer scaled on its own (or its rotations copied onto its rig)'],
  ['both', 'Both', 'The result, with the naive retarget as a ghost over it'],
];

function CompareSwitchView({ value, onChange, disabled }) {
  return (
    <div className="compare-switch" role="radiogroup" aria-label="Show" data-testid="compare-switch" data-mode={value}>
      {COMPARE_MODES.map(([key, label, help]) => (
        <label key={key} className={value === key ? 'on' : undefined} title={help}>
          <input
            type="radio"
            className="visually-hidden"
            name="compare"
            value={key}
            checked={value === key}
            disabled={disabled}
            onChange={() => onChange(key)}
          />
          {label}
        </label>
      ))}
    </div>
  );
}

/** Memoised: the page re-renders on every frame of playback, this only when its props change. */
export const CompareSwitch = memo(CompareSwitchView);

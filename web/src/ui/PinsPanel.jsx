// Pinned contacts: "Pin <joint> to…" for the selected joint (then a click on the partner's joint in the
// view), one row per pin (its two joints and frames, both editable) with a remove button, and, after a
// solve, how closely the result holds each pin's distance.
import { memo } from 'react';
import { NumberField } from './Slider.jsx';

// the solved run's pin errors are keyed as useRunResult keys them (the solver's pin: vertices and frames)
const pinKey = (p) => `${p.a.vertex}-${p.b.vertex}-${Math.min(p.from, p.to)}-${Math.max(p.from, p.to)}`;
const jointName = (names, jointNames, e) => `${names[e.character]} ${jointNames[e.character]?.[e.joint] ?? '?'}`;

function PinsPanelView({ pins, names, jointNames, selection, picking, onStart, onCancel, dispatch, errors }) {
  const frame = (p, key) => (v) =>
    dispatch({ type: 'updatePin', id: p.id, patch: { [key]: Math.max(0, Math.round(v)) } }, `pin${key}:${p.id}`);
  return (
    <div className="pins">
      {picking ? (
        <p className="pin-picking">
          Click the joint to pin {jointName(names, jointNames, picking)} to.{' '}
          <button type="button" className="small-button" onClick={onCancel}>
            Cancel
          </button>
        </p>
      ) : selection ? (
        <button type="button" className="small-button" onClick={onStart}>
          Pin {jointNames[selection.character]?.[selection.joint]} to…
        </button>
      ) : (
        <p className="dim">Click a joint in the view, then “Pin to…” and the joint it should stay on.</p>
      )}
      {pins.length > 0 && (
        <ul className="pin-list" aria-label="Pinned contacts">
          {pins.map((p, k) => (
            <li key={p.id} data-pin={`${p.a.vertex}-${p.b.vertex}`}>
              <span className="pin-joints">
                {jointName(names, jointNames, p.a)} ↔ {jointName(names, jointNames, p.b)}
              </span>
              <NumberField label={`Pin ${k + 1} from frame`} value={p.from} min={0} onChange={frame(p, 'from')} />
              <NumberField label={`Pin ${k + 1} to frame`} value={p.to} min={0} onChange={frame(p, 'to')} />
              {errors?.[pinKey(p)] && (
                <span className="dim" data-testid="pin-error">
                  held within {errors[pinKey(p)].meanMm.toFixed(1)} mm (worst {errors[pinKey(p)].maxMm.toFixed(1)} mm)
                </span>
              )}
              <button
                type="button"
                className="icon-button"
                aria-label={`Remove pin ${k + 1}`}
                onClick={() => dispatch({ type: 'removePin', id: p.id })}
              >
                ✕
              </button>
            </li>
          ))}
        </ul>
      )}
    </div>
  );
}

/** Memoised: the page re-renders on every frame of playback, this only when its props change. */
export const PinsPanel = memo(PinsPanelView);

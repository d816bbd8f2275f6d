// Posture edits: one row per edit (character, joint, frame), selectable; the selected one can
// change its frame, fade range and target, or be deleted.
import { memo } from 'react';
import { NumberField } from './Slider.jsx';

function EditsPanelView({ edits, names, jointNames, selectedId, onSelect, dispatch, onGoTo }) {
  if (!edits.length)
    return <p className="dim">Click a joint in the view, then drag the gizmo to add a posture edit.</p>;
  const sel = edits.find((e) => e.id === selectedId);
  return (
    <div className="edits">
      <ul className="edit-list" aria-label="Posture edits">
        {edits.map((e) => (
          <li key={e.id}>
            <button
              type="button"
              className={`edit-row${e.id === selectedId ? ' selected' : ''}`}
              aria-pressed={e.id === selectedId}
              onClick={() => {
                onSelect(e.id);
                onGoTo?.(e.frame);
              }}
            >
              {names[e.character]} {jointNames[e.character]?.[e.joint]} @ {e.frame}
            </button>
            <button
              type="button"
              className="icon-button"
              aria-label={`Delete edit ${e.id}`}
              onClick={() => dispatch({ type: 'removeEdit', id: e.id })}
            >
              ✕
            </button>
          </li>
        ))}
      </ul>
      {sel && (
        <div className="edit-detail">
          <NumberField
            label="Edit frame"
            value={sel.frame}
            min={0}
            onChange={(v) =>
              dispatch({ type: 'updateEdit', id: sel.id, patch: { frame: Math.max(0, Math.round(v)) } }, `ef:${sel.id}`)
            }
          />
          <NumberField
            label="Fade in (frames)"
            value={sel.fadeIn}
            min={0}
            max={1000}
            onChange={(v) =>
              dispatch(
                { type: 'updateEdit', id: sel.id, patch: { fadeIn: Math.max(0, Math.round(v)) } },
                `fi:${sel.id}`,
              )
            }
          />
          <NumberField
            label="Fade out (frames)"
            value={sel.fadeOut}
            min={0}
            max={1000}
            onChange={(v) =>
              dispatch(
                { type: 'updateEdit', id: sel.id, patch: { fadeOut: Math.max(0, Math.round(v)) } },
                `fo:${sel.id}`,
              )
            }
          />
          {['x', 'y', 'z'].map((axis, k) => (
            <NumberField
              key={axis}
              label={`Target ${axis} (m)`}
              value={Number(sel.target[k].toFixed(3))}
              step={0.01}
              onChange={(v) => {
                const t = [...sel.target];
                t[k] = v;
                dispatch({ type: 'updateEdit', id: sel.id, patch: { target: t } }, `et:${sel.id}:${k}`);
              }}
            />
          ))}
          <button type="button" className="small-button" onClick={() => dispatch({ type: 'removeEdit', id: sel.id })}>
            Delete edit
          </button>
        </div>
      )}
    </div>
  );
}

/** Memoised: the page re-renders on every frame of playback, this only when its props change. */
export const EditsPanel = memo(EditsPanelView);

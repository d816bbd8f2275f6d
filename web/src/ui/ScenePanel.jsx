// The scene's characters: colour, name (renamable), units, time offset, uniform scale and
// per-segment scales, and what `extra(i, name)` adds to a card (the target character).
// Sliders are named "<character> scale" and "<character> arms scale".
import { memo } from 'react';
import { Slider, NumberField, Select } from './Slider.jsx';
import { CharacterHeight } from './CharacterHeight.jsx';
import { UNIT_CANDIDATES } from '../../../core/scene/units.js';

const SEGMENTS = ['arms', 'legs', 'spine', 'head'];

function unitOptions(current) {
  const opts = UNIT_CANDIDATES.map((u) => [String(u.meters), `${u.name} (${u.meters.toPrecision(3)} m)`]);
  if (!UNIT_CANDIDATES.some((u) => String(u.meters) === String(current))) opts.push([String(current), `${current} m`]);
  return opts;
}

function ScenePanelView({ characters, doc, dispatch, disabled, extra = null }) {
  if (!characters.length || !doc) return <p className="dim">No characters loaded.</p>;
  return (
    <ul className="character-list">
      {characters.map((c, i) => {
        const d = doc.characters[i];
        if (!d) return null;
        const name = d.name;
        return (
          <li key={i} className="character-card">
            <div className="character-head">
              <i className="swatch" style={{ background: c.color }} aria-hidden="true" />
              <input
                className="character-name"
                aria-label={`Character ${i + 1} name`}
                value={name}
                onChange={(e) => dispatch({ type: 'rename', index: i, name: e.target.value }, `rename:${i}`)}
              />
              <span className="dim">{c.parents.length} joints</span>
            </div>
            <Slider
              label={`${name} scale`}
              value={d.scale}
              min={0.5}
              max={1.5}
              step={0.01}
              disabled={disabled}
              onChange={(v) => dispatch({ type: 'scale', index: i, scale: v }, `scale:${i}`)}
            />
            <CharacterHeight figure={c} name={name} scale={d.scale} index={i} />
            <details className="segments">
              <summary>Segments, units, time offset</summary>
              {SEGMENTS.map((s) => (
                <Slider
                  key={s}
                  label={`${name} ${s} scale`}
                  value={d.segmentScale[s]}
                  min={0.5}
                  max={1.5}
                  step={0.01}
                  disabled={disabled}
                  onChange={(v) => dispatch({ type: 'segmentScale', index: i, segment: s, value: v }, `seg:${i}:${s}`)}
                />
              ))}
              <Select
                label={`${name} units`}
                value={String(d.unitMeters)}
                options={unitOptions(d.unitMeters)}
                disabled={disabled}
                onChange={(v) => dispatch({ type: 'units', index: i, unitMeters: Number(v) })}
              />
              <NumberField
                label={`${name} time offset (frames)`}
                value={d.offset}
                min={-10000}
                max={10000}
                disabled={disabled}
                onChange={(v) => dispatch({ type: 'offset', index: i, offset: v }, `offset:${i}`)}
              />
            </details>
            {extra?.(i, name)}
          </li>
        );
      })}
    </ul>
  );
}

/** Memoised: the page re-renders on every frame of playback, this only when its props change. */
export const ScenePanel = memo(ScenePanelView);

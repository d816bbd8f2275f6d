// Solver settings: a quality preset up front (Fast / Balanced / Best); the paper's terms under
// "Advanced", each with a one-line help: method, solver, keyframes, iterations, collisions,
// balance, weights. Every change re-solves (the app debounces).
import { memo } from 'react';
import { NumberField, Select } from './Slider.jsx';
import { Toggle } from './Toggle.jsx';
import { SETTING, SETTINGS } from '../../../core/solver/settings-schema.js';
import { QUALITY_PRESETS, presetOf } from '../model/quality-presets.js';
import { shownWeights, solveIterations } from '../../../core/rig/solve-defaults.js';

// Labels, ranges, words and hints of the controls: core/solver/settings-schema.js (entries with a ui).
const WEIGHT_FIELDS = SETTINGS.filter((s) => s.ui && s.key.startsWith('w.'));

function SettingSelect({ name, settings, set, disabled }) {
  const s = SETTING[name];
  return (
    <Select
      label={s.ui.label}
      value={settings[name]}
      disabled={disabled}
      hint={s.ui.hint}
      options={Object.entries(s.choices)}
      onChange={(v) => set({ [name]: v })}
    />
  );
}

// A whole number of the schema's, within the editor's range (ui.min/max, else the engine's).
function SettingNumber({ name, settings, set, disabled, debounceKey }) {
  const s = SETTING[name];
  const min = s.ui.min ?? s.min,
    max = s.ui.max ?? s.max;
  return (
    <NumberField
      label={s.ui.label}
      value={settings[name]}
      min={min}
      max={max}
      disabled={disabled}
      hint={s.ui.hint}
      onChange={(v) => set({ [name]: Math.min(max, Math.max(min, Math.round(v))) }, debounceKey ?? name)}
    />
  );
}

function SettingToggle({ name, settings, set, disabled }) {
  const s = SETTING[name];
  return (
    <Toggle
      label={s.ui.label}
      checked={settings[name]}
      disabled={disabled}
      hint={s.ui.hint}
      onChange={(v) => set({ [name]: v })}
    />
  );
}

function QualityPresets({ settings, set, disabled }) {
  const current = presetOf(settings);
  return (
    <fieldset className="quality" data-testid="quality" data-preset={current ?? 'custom'}>
      <legend>Quality</legend>
      <div className="quality-options">
        {QUALITY_PRESETS.map((p) => (
          <label key={p.key} className={current === p.key ? 'on' : undefined} title={p.help}>
            <input
              type="radio"
              className="visually-hidden"
              name="quality"
              value={p.key}
              checked={current === p.key}
              disabled={disabled}
              onChange={() => set(p.patch)}
            />
            {p.label}
          </label>
        ))}
      </div>
      <p className="field-hint">
        {current ? QUALITY_PRESETS.find((p) => p.key === current).help : 'Custom: set under Advanced'}
      </p>
    </fieldset>
  );
}

// bones: the solver input's (their lengthScale tells a rig scene, whose solve takes the rig weights and Lv1)
function SolverPanelView({ settings, dispatch, disabled, bones }) {
  if (!settings) return null;
  const set = (patch, key) => dispatch({ type: 'settings', patch }, key);
  const shown = shownWeights(settings.weights, bones ?? []);
  // the iterations the solve gets: on a rig scene the rig's where the user left the default
  const iterations = { ...settings, ...solveIterations(settings, bones ?? []) };
  const mr = settings.method === 'mr';
  const field = { settings, set, disabled };
  return (
    <div className="solver-settings">
      <QualityPresets settings={settings} set={set} disabled={disabled} />
      <details className="advanced">
        <summary>Advanced</summary>
        <SettingSelect name="method" {...field} />
        <SettingSelect name="solver" {...field} />
        {mr && (
          <>
            <SettingSelect name="keyframeMethod" {...field} />
            <Select
              label="Keyframes by"
              value={settings.keyframeMode}
              disabled={disabled}
              hint="Give the widest gap between keyframes, or their number"
              options={[
                ['gap', 'Maximum gap'],
                ['count', 'Count'],
              ]}
              onChange={(v) => set({ keyframeMode: v })}
            />
            <SettingNumber name={settings.keyframeMode === 'count' ? 'keyframes' : 'maxGap'} {...field} />
            <SettingNumber name="lv0" {...field} />
            <SettingNumber name="lv1" {...field} settings={iterations} />
          </>
        )}
        {!mr && <SettingNumber name="spIterations" debounceKey="sp" {...field} />}
        <SettingToggle name="collisions" {...field} />
        <SettingToggle name="balance" {...field} />
        <SettingToggle name="cleanFootSkate" {...field} />
        {WEIGHT_FIELDS.map((s) => {
          const k = s.key.slice(2);
          // on a rig scene the rig's defaults are applied (core/rig/solve-defaults.js): show them
          const rigDefault = shown.fromRig.has(k);
          return (
            <NumberField
              key={k}
              label={`${s.ui.label} weight`}
              value={shown.values[k]}
              min={s.min}
              max={s.ui.max}
              step="any"
              disabled={disabled}
              hint={rigDefault ? `${s.ui.hint} (the rigs' default; without a rig ${s.default})` : s.ui.hint}
              onChange={(v) => dispatch({ type: 'weight', name: k, value: v }, `w:${k}`)}
            />
          );
        })}
        <button
          type="button"
          className="small-button"
          disabled={disabled}
          onClick={() => dispatch({ type: 'resetWeights' })}
        >
          Default weights
        </button>
      </details>
    </div>
  );
}

/** Memoised: the page re-renders on every frame of playback, this only when its props change. */
export const SolverPanel = memo(SolverPanelView);

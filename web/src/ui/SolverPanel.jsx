// Solver settings: method, keyframes, iterations, clean foot skate; weights, collisions and balance under
// "Advanced". Every change re-solves (the app debounces).
import { NumberField, Select } from './Slider.jsx';
import { Toggle } from './Toggle.jsx';
import { SETTING, SETTINGS } from '../../../core/solver/settings-schema.js';

// Labels, ranges, words and help of the controls: core/solver/settings-schema.js (entries with a ui).
const WEIGHTS = SETTINGS.filter((s) => s.ui && s.key.startsWith('w.'));
const options = (key) => Object.entries(SETTING[key].choices);

function SettingSelect({ name, settings, set, disabled }) {
  const s = SETTING[name];
  return <Select label={s.ui.label} value={settings[name]} disabled={disabled} options={options(name)}
    onChange={(v) => set({ [name]: v })} />;
}

// A whole number of the schema's, within the editor's range (ui.min/max, else the engine's).
function SettingNumber({ name, settings, set, disabled, debounceKey }) {
  const s = SETTING[name];
  const min = s.ui.min ?? s.min, max = s.ui.max ?? s.max;
  return <NumberField label={s.ui.label} value={settings[name]} min={min} max={max} disabled={disabled}
    onChange={(v) => set({ [name]: Math.min(max, Math.max(min, Math.round(v))) }, debounceKey ?? name)} />;
}

export function SolverPanel({ settings, dispatch, disabled }) {
  if (!settings) return null;
  const set = (patch, key) => dispatch({ type: 'settings', patch }, key);
  const mr = settings.method === 'mr';
  const field = { settings, set, disabled };
  return (
    <div className="solver-settings">
      <SettingSelect name="method" {...field} />
      <SettingSelect name="solver" {...field} />
      {mr && (
        <>
          <SettingSelect name="keyframeMethod" {...field} />
          <Select label="Keyframes by" value={settings.keyframeMode} disabled={disabled}
            options={[['gap', 'Maximum gap'], ['count', 'Count']]} onChange={(v) => set({ keyframeMode: v })} />
          <SettingNumber name={settings.keyframeMode === 'count' ? 'keyframes' : 'maxGap'} {...field} />
          <SettingNumber name="lv0" {...field} />
          <SettingNumber name="lv1" {...field} />
        </>
      )}
      {!mr && <SettingNumber name="spIterations" debounceKey="sp" {...field} />}
      <Toggle label={SETTING.cleanFootSkate.ui.label} checked={settings.cleanFootSkate} disabled={disabled}
        hint="planted feet held still, the input's own skate removed (off: feet follow the input)"
        onChange={(v) => set({ cleanFootSkate: v })} />
      <details className="advanced">
        <summary>Advanced</summary>
        {['collisions', 'balance'].map((k) => (
          <Toggle key={k} label={SETTING[k].ui.label} checked={settings[k]} disabled={disabled} onChange={(v) => set({ [k]: v })} />
        ))}
        {WEIGHTS.map((s) => {
          const k = s.key.slice(2);
          return <NumberField key={k} label={`${s.ui.label} weight`} value={settings.weights[k]} min={s.min} max={s.ui.max}
            step="any" disabled={disabled} onChange={(v) => dispatch({ type: 'weight', name: k, value: v }, `w:${k}`)} />;
        })}
        <button type="button" className="small-button" disabled={disabled} onClick={() => dispatch({ type: 'resetWeights' })}>Default weights</button>
      </details>
    </div>
  );
}

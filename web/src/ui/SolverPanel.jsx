// Solver settings: method, keyframes, iterations, clean foot skate; weights, collisions and balance under
// "Advanced". Every change re-solves (the app debounces).
import { NumberField, Select } from './Slider.jsx';
import { Toggle } from './Toggle.jsx';
import { DEFAULT_WEIGHTS } from '../../../core/editor/document.js';

const WEIGHT_LABELS = {
  laplacian: 'Laplacian', acceleration: 'Acceleration', velocity: 'Velocity', bone: 'Bone length', collision: 'Collision',
  balance: 'Balance', position: 'Position (layout)', contact: 'Contact', edit: 'Posture edit',
};

export function SolverPanel({ settings, dispatch, disabled }) {
  if (!settings) return null;
  const set = (patch, key) => dispatch({ type: 'settings', patch }, key);
  const mr = settings.method === 'mr';
  return (
    <div className="solver-settings">
      <Select label="Method" value={settings.method} disabled={disabled}
        options={[['mr', 'Multiresolution (MR)'], ['sp', 'Spacetime (SP)']]} onChange={(v) => set({ method: v })} />
      <Select label="Solver" value={settings.solver} disabled={disabled}
        options={[['lg', 'Local-global (fast)'], ['gn', 'Gauss-Newton (precise, 10-50x slower)']]} onChange={(v) => set({ solver: v })} />
      {mr && (
        <>
          <Select label="Keyframe method" value={settings.keyframeMethod} disabled={disabled}
            options={[['fd', 'Frame decimation (FD)'], ['cs', 'Curve simplification (CS)']]} onChange={(v) => set({ keyframeMethod: v })} />
          <Select label="Keyframes by" value={settings.keyframeMode} disabled={disabled}
            options={[['gap', 'Maximum gap'], ['count', 'Count']]} onChange={(v) => set({ keyframeMode: v })} />
          {settings.keyframeMode === 'count'
            ? <NumberField label="Keyframe count" value={settings.keyframes} min={2} max={2000} disabled={disabled} onChange={(v) => set({ keyframes: Math.max(2, Math.round(v)) }, 'keyframes')} />
            : <NumberField label="Maximum gap (frames)" value={settings.maxGap} min={1} max={200} disabled={disabled} onChange={(v) => set({ maxGap: Math.max(1, Math.round(v)) }, 'maxGap')} />}
          <NumberField label="Lv0 iterations" value={settings.lv0} min={0} max={200} disabled={disabled} onChange={(v) => set({ lv0: Math.max(0, Math.round(v)) }, 'lv0')} />
          <NumberField label="Lv1 iterations" value={settings.lv1} min={0} max={200} disabled={disabled} onChange={(v) => set({ lv1: Math.max(0, Math.round(v)) }, 'lv1')} />
        </>
      )}
      {!mr && <NumberField label="SP iterations" value={settings.spIterations} min={0} max={200} disabled={disabled} onChange={(v) => set({ spIterations: Math.max(0, Math.round(v)) }, 'sp')} />}
      <Toggle label="Clean foot skate" checked={settings.cleanFootSkate} disabled={disabled}
        hint="planted feet held still, the input's own skate removed (off: feet follow the input)"
        onChange={(v) => set({ cleanFootSkate: v })} />
      <details className="advanced">
        <summary>Advanced</summary>
        <Toggle label="Collisions" checked={settings.collisions} disabled={disabled} onChange={(v) => set({ collisions: v })} />
        <Toggle label="Balance constraint" checked={settings.balance} disabled={disabled} onChange={(v) => set({ balance: v })} />
        {Object.keys(DEFAULT_WEIGHTS).map((k) => (
          <NumberField key={k} label={`${WEIGHT_LABELS[k]} weight`} value={settings.weights[k]} min={0} max={1000} step="any" disabled={disabled}
            onChange={(v) => dispatch({ type: 'weight', name: k, value: v }, `w:${k}`)} />
        ))}
        <button type="button" className="small-button" disabled={disabled} onClick={() => dispatch({ type: 'resetWeights' })}>Default weights</button>
      </details>
    </div>
  );
}

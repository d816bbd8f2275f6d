// Solver settings: a quality preset up front (Fast / Balanced / Best); the paper's terms under
// "Advanced", each with a one-line help: method, solver, keyframes, iterations, collisions,
// balance, weights. Every change re-solves (the app debounces).
import { memo } from 'react';
import { NumberField, Select } from './Slider.jsx';
import { Toggle } from './Toggle.jsx';
import { DEFAULT_WEIGHTS } from '../../../core/editor/document.js';
import { QUALITY_PRESETS, presetOf } from '../model/quality-presets.js';

const WEIGHTS = {
  laplacian: ['Laplacian', "keeps the interaction mesh's local shape (the paper's main term)"],
  acceleration: ['Acceleration', "keeps the motion as smooth as the capture's"],
  velocity: ['Velocity', "keeps the joints' speeds close to the capture's"],
  bone: ['Bone length', 'holds the bones at their scaled lengths'],
  collision: ['Collision', "pushes the bodies' capsules apart"],
  balance: ['Balance', 'keeps each centre of gravity over the feet (with Balance on)'],
  position: ['Position (layout)', 'keeps each performer near where naive scaling puts them'],
  contact: ['Contact', 'holds touching body parts at their captured distance'],
  edit: ['Posture edit', 'how strongly a posture edit pulls its joint'],
};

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

function SolverPanelView({ settings, dispatch, disabled }) {
  if (!settings) return null;
  const set = (patch, key) => dispatch({ type: 'settings', patch }, key);
  const mr = settings.method === 'mr';
  const int = (lo) => (v) => Math.max(lo, Math.round(v));
  return (
    <div className="solver-settings">
      <QualityPresets settings={settings} set={set} disabled={disabled} />
      <details className="advanced">
        <summary>Advanced</summary>
        <Select
          label="Method"
          value={settings.method}
          disabled={disabled}
          hint="MR solves keyframes first, then windows between them; SP the whole clip at once"
          options={[
            ['mr', 'Multiresolution (MR)'],
            ['sp', 'Spacetime (SP)'],
          ]}
          onChange={(v) => set({ method: v })}
        />
        <Select
          label="Solver"
          value={settings.solver}
          disabled={disabled}
          hint="Local-global is fast; Gauss-Newton reaches lower errors, slowly"
          options={[
            ['lg', 'Local-global (fast)'],
            ['gn', 'Gauss-Newton (precise, 10-50x slower)'],
          ]}
          onChange={(v) => set({ solver: v })}
        />
        {mr && (
          <>
            <Select
              label="Keyframe method"
              value={settings.keyframeMethod}
              disabled={disabled}
              hint="How keyframes are picked: every few frames (FD) or where the motion turns (CS)"
              options={[
                ['fd', 'Frame decimation (FD)'],
                ['cs', 'Curve simplification (CS)'],
              ]}
              onChange={(v) => set({ keyframeMethod: v })}
            />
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
            {settings.keyframeMode === 'count' ? (
              <NumberField
                label="Keyframe count"
                value={settings.keyframes}
                min={2}
                max={2000}
                disabled={disabled}
                hint="More keyframes: slower Lv0, closer result"
                onChange={(v) => set({ keyframes: int(2)(v) }, 'keyframes')}
              />
            ) : (
              <NumberField
                label="Maximum gap (frames)"
                value={settings.maxGap}
                min={1}
                max={200}
                disabled={disabled}
                hint="Frames between keyframes at most"
                onChange={(v) => set({ maxGap: int(1)(v) }, 'maxGap')}
              />
            )}
            <NumberField
              label="Lv0 iterations"
              value={settings.lv0}
              min={0}
              max={200}
              disabled={disabled}
              hint="Iterations on the keyframes (the coarse level)"
              onChange={(v) => set({ lv0: int(0)(v) }, 'lv0')}
            />
            <NumberField
              label="Lv1 iterations"
              value={settings.lv1}
              min={0}
              max={200}
              disabled={disabled}
              hint="Iterations on each window between keyframes"
              onChange={(v) => set({ lv1: int(0)(v) }, 'lv1')}
            />
          </>
        )}
        {!mr && (
          <NumberField
            label="SP iterations"
            value={settings.spIterations}
            min={0}
            max={200}
            disabled={disabled}
            hint="Iterations on the whole clip"
            onChange={(v) => set({ spIterations: int(0)(v) }, 'sp')}
          />
        )}
        <Toggle
          label="Collisions"
          checked={settings.collisions}
          disabled={disabled}
          onChange={(v) => set({ collisions: v })}
          hint="keep the bodies from passing through each other"
        />
        <Toggle
          label="Balance constraint"
          checked={settings.balance}
          disabled={disabled}
          onChange={(v) => set({ balance: v })}
          hint="keep each centre of gravity over its feet"
        />
        <Toggle
          label="Clean foot skate"
          checked={settings.cleanFootSkate}
          disabled={disabled}
          hint="planted feet held still, the input's own skate removed (off: feet follow the input)"
          onChange={(v) => set({ cleanFootSkate: v })}
        />
        {Object.keys(DEFAULT_WEIGHTS).map((k) => (
          <NumberField
            key={k}
            label={`${WEIGHTS[k]?.[0] ?? k} weight`}
            value={settings.weights[k]}
            min={0}
            max={1000}
            step="any"
            disabled={disabled}
            hint={WEIGHTS[k]?.[1]}
            onChange={(v) => dispatch({ type: 'weight', name: k, value: v }, `w:${k}`)}
          />
        ))}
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

// Quality presets for the Solver panel: Fast / Balanced / Best, each a patch of the solver
// settings the document already has. Balanced is the declared defaults (DEFAULT_SETTINGS);
// Fast halves their iterations and doubles the keyframe gap; Best runs Gauss-Newton (the
// paper's solver, 10-50x slower) at the defaults' iterations. Values are read from the
// declaration, never copied here.
import { DEFAULT_SETTINGS } from '../../../core/editor/document.js';

const D = DEFAULT_SETTINGS;
const half = (n) => Math.max(1, Math.round(n / 2));
const base = { method: D.method, keyframeMode: D.keyframeMode, keyframeMethod: D.keyframeMethod };

export const QUALITY_PRESETS = Object.freeze([
  {
    key: 'fast',
    label: 'Fast',
    help: 'Half the iterations and keyframes twice as far apart: quickest to see a result',
    patch: { ...base, solver: 'lg', maxGap: D.maxGap * 2, lv0: half(D.lv0), lv1: half(D.lv1) },
  },
  {
    key: 'balanced',
    label: 'Balanced',
    help: 'The defaults: local-global iterations, a keyframe every few frames',
    patch: { ...base, solver: D.solver, maxGap: D.maxGap, lv0: D.lv0, lv1: D.lv1 },
  },
  {
    key: 'best',
    label: 'Best',
    help: "Gauss-Newton, the paper's solver: the lowest errors, 10-50x slower",
    patch: { ...base, solver: 'gn', maxGap: D.maxGap, lv0: D.lv0, lv1: D.lv1 },
  },
]);

/** The preset the settings are on, or null (changed by hand under Advanced). */
export function presetOf(settings) {
  if (!settings) return null;
  const p = QUALITY_PRESETS.find(({ patch }) => Object.entries(patch).every(([k, v]) => settings[k] === v));
  return p ? p.key : null;
}

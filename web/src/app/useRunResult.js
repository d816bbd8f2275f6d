// The last finished run of the current scene, kept while the next one streams: its report, the
// per-character bone error per frame, the iteration series, the scales it was solved at, and
// the keyframe-count curve (asked of the session once per result). Cleared on a new scene.
import { useEffect, useState } from 'react';
import { useKeyedState } from './useKeyed.js';
import { iterationSeries, keyframeCounts } from '../model/measures.js';
import { pinDistanceError } from '../../../core/solver/pins.js';

/** The run's pins, by `a-b-from-to`: how closely its positions hold each one's distance ({ meanMm, maxMm }). */
const pinErrors = (input, positions, run) =>
  Object.fromEntries(
    (run?.pins ?? []).map((p) => [`${p.a}-${p.b}-${p.from}-${p.to}`, pinDistanceError(input, positions, p, run)]),
  );

/**
 * run: the settings the report was solved with (not the document's now); positions: the run's
 * result (final once the report is there).
 */
export function useRunResult({ scene, input, report, positions, run, controller, sessionReady }) {
  const [result, setResult] = useKeyedState(null, scene);
  const [curve, setCurve] = useKeyedState(null, scene);
  // a new report (with its positions and settings) is a new result; nothing else is
  const [seen, setSeen] = useState(report);
  if (report !== seen) {
    setSeen(report);
    if (report)
      setResult({
        report,
        perCharacter: report.metrics?.boneErrorPctPerCharacterPerFrame ?? null,
        iterations: iterationSeries(report),
        scale: run?.scale ?? null,
        scales: run ? { scale: run.scale, segmentScale: run.segmentScale } : null,
        positions,
        pinErrors: input && positions ? pinErrors(input, positions, run) : {},
      });
  }
  const frames = input?.frames ?? 0;
  useEffect(() => {
    if (!result || curve || !sessionReady || !controller || !frames) return undefined;
    let alive = true;
    controller.keyframeCurve(keyframeCounts(frames)).then(
      (c) => {
        if (alive) setCurve(c);
      },
      () => {},
    );
    return () => {
      alive = false;
    };
  }, [result, curve, sessionReady, controller, frames, setCurve]);
  return { result, curve };
}

// The last finished run of the current scene, kept while the next one streams: its report, the
// per-character bone error per frame, the iteration series, the scales it was solved at, and
// the keyframe-count curve (asked of the session once per result). Cleared on a new scene.
import { useEffect, useState } from 'react';
import { iterationSeries, keyframeCounts } from '../model/measures.js';

/** runScale: the scales the report was solved at (the run's settings, not the document's now). */
export function useRunResult({ scene, input, report, runScale, controller, sessionReady }) {
  const [result, setResult] = useState(null);
  const [curve, setCurve] = useState(null);
  useEffect(() => { setResult(null); setCurve(null); }, [scene]);
  useEffect(() => {
    if (!report) return;
    setResult({
      report,
      perCharacter: report.metrics?.boneErrorPctPerCharacterPerFrame ?? null,
      iterations: iterationSeries(report),
      scale: runScale,
    });
  }, [report, runScale]);
  const frames = input?.frames ?? 0;
  useEffect(() => {
    if (!result || curve || !sessionReady || !controller || !frames) return undefined;
    let alive = true;
    controller.keyframeCurve(keyframeCounts(frames)).then((c) => { if (alive) setCurve(c); }, () => {});
    return () => { alive = false; };
  }, [result, curve, sessionReady, controller, frames]);
  return { result, curve };
}

// The naive retarget beside the result: its positions at the document's scales (the viewer
// shows them instead of the result, or as a ghost over it), the ghost figures (the rotation
// copy's joints for a performer on a target rig, else the scaled copy), and, once a run has
// finished, the frames where naive breaks a contact, slides a foot or interpenetrates, and where
// the result does (at the run's scales, with the run's plants).
// An input built in the take worker has both computed there (inputClient: solver-input-client.js);
// until they are back there is no naive track and no break rows (after a first run: the last
// run's rows, stale).
import { useEffect, useMemo, useState } from 'react';
import { useKeyed } from './useKeyed.js';
import { viewerFigures, vertexTrack } from './display-track.js';
import { naiveRetarget, scaledRadii } from '../../../core/solver/naive-retarget.js';
import { breakFrames } from '../model/naive-breaks.js';

const scalesOf = (s) => (s ? { scale: s.scale, segmentScale: s.segmentScale } : null);

/**
 * compute() here, or ask() of the take worker (-> a promise); null while it is not there. Both are
 * new closures every render over what `key` holds, so `key` alone decides when they run again.
 */
function useOffThread(key, compute, ask) {
  // eslint-disable-next-line react-hooks/exhaustive-deps -- compute and ask read what key holds
  const here = useMemo(() => (ask ? null : compute?.()), [key]);
  const [got, setGot] = useState(null); // { key, value }
  useEffect(() => {
    if (!ask) return undefined;
    let current = true;
    ask().then(
      (value) => current && setGot({ key, value }),
      (e) => current && console.error(e), // a stale ask's input may be released by then
    );
    return () => {
      current = false;
    };
    // eslint-disable-next-line react-hooks/exhaustive-deps -- ask reads what key holds
  }, [key]);
  return ask ? (got?.key === key ? got.value : null) : (here ?? null);
}

/** ghostShown: the ghost figures are asked for ("Both"): their joint frames are made only then. */
export function useNaiveView({ scene, input, settings, result, targetMotions, targets, inputClient, ghostShown }) {
  // the scales by value: a new settings object with the same scales keeps the naive positions
  const scales = useKeyed(scalesOf(settings), JSON.stringify(scalesOf(settings)));
  const inWorker = !!input && !!inputClient?.holds(input);
  const naiveKey = useMemo(() => (input && scales ? { input, scales } : null), [input, scales]);
  const positions = useOffThread(
    naiveKey,
    naiveKey && (() => naiveRetarget(input, scales)),
    naiveKey && inWorker && (() => inputClient.naive(input, scales)),
  );
  const track = useMemo(() => (positions ? vertexTrack(input, positions) : null), [input, positions]);
  const figures = useMemo(() => {
    if (!scene || !positions || !ghostShown) return null;
    const scaled = viewerFigures(scene, input, positions);
    return scaled.map((fig, c) => {
      const naive = targets?.[c] && targetMotions?.[c]?.naive;
      if (!naive?.world) return fig;
      const joints = targets[c].rig.joints;
      return {
        ...fig,
        jointNames: joints.map((j) => j.name),
        parents: Int32Array.from(joints, (j) => j.parent),
        frames: Float32Array.from(naive.world),
        vertexOf: null, // the rig's joint frames, J * 3 each
        stride: joints.length,
        frameCount: input.frames,
      };
    });
  }, [scene, input, positions, targets, targetMotions, ghostShown]);

  // marks: only for a finished run, at its scales (a slider drag does not recompute them)
  const breaksKey = useMemo(
    () => (result?.report && input && result.scales ? { result, input } : null),
    [result, input],
  );
  const fresh = useOffThread(
    breaksKey,
    breaksKey &&
      (() => {
        const opts = { plants: result.report.plants ?? [], radii: scaledRadii(input, result.scales) };
        return {
          naive: breakFrames(input, naiveRetarget(input, result.scales), opts),
          result: result.positions ? breakFrames(input, result.positions, opts) : null,
        };
      }),
    breaksKey &&
      inWorker &&
      (() =>
        inputClient.breaks(input, {
          scales: result.scales,
          plants: result.report.plants ?? [],
          positions: result.positions ?? null,
        })),
  );
  // While a new run's marks are made (its solve, then the worker), the last ones of this input stay,
  // marked stale: the rows keep their place, so the view above them does not jump twice per edit
  // (and a joint pressed in that moment is where it is drawn).
  const [held, setHeld] = useState(null); // { input, breaks }: the last fresh marks
  if (fresh && held?.breaks !== fresh) setHeld({ input, breaks: fresh }); // React's "state from the last render"
  const breaks = useMemo(
    () => fresh ?? (held?.input === input ? { ...held.breaks, stale: true } : null),
    [fresh, held, input],
  );
  return { positions, track, figures, breaks };
}

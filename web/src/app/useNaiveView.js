// The naive retarget beside the result: its positions at the document's scales (the viewer
// shows them instead of the result, or as a ghost over it), the ghost figures (the rotation
// copy's joints for a performer on a target rig, else the scaled copy), and, once a run has
// finished, the frames where naive breaks a contact, slides a foot or interpenetrates, and where
// the result does (at the run's scales, with the run's plants).
import { useMemo } from 'react';
import { useKeyed } from './useKeyed.js';
import { viewerFigures, vertexTrack } from './display-track.js';
import { naiveRetarget, scaledRadii } from '../../../core/solver/naive-retarget.js';
import { breakFrames } from '../model/naive-breaks.js';

const scalesOf = (s) => (s ? { scale: s.scale, segmentScale: s.segmentScale } : null);

export function useNaiveView({ scene, input, settings, result, targetMotions, targets }) {
  // the scales by value: a new settings object with the same scales keeps the naive positions
  const scales = useKeyed(scalesOf(settings), JSON.stringify(scalesOf(settings)));
  const positions = useMemo(() => (input && scales ? naiveRetarget(input, scales) : null), [input, scales]);
  const track = useMemo(() => (positions ? vertexTrack(input, positions) : null), [input, positions]);
  const figures = useMemo(() => {
    if (!scene || !positions) return null;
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
        frameCount: input.frames,
      };
    });
  }, [scene, input, positions, targets, targetMotions]);

  // marks: only for a finished run, at its scales (a slider drag does not recompute them)
  const breaks = useMemo(() => {
    const scales = result?.scales;
    if (!result?.report || !input || !scales) return null;
    const opts = { plants: result.report.plants ?? [], radii: scaledRadii(input, scales) };
    return {
      naive: breakFrames(input, naiveRetarget(input, scales), opts),
      result: result.positions ? breakFrames(input, result.positions, opts) : null,
    };
  }, [result, input]);
  return { positions, track, figures, breaks };
}

// The clip's facts: solver frames, rate and length, the source's frames and rate, vertices.
import { memo } from 'react';
function ClipFactsView({ frames, fps, sourceFrames, sourceFps, vertices }) {
  const rate = (x) => Math.round(x * 100) / 100;
  return (
    <dl className="facts">
      <dt>Frames</dt>
      <dd>{frames}</dd>
      <dt>Rate</dt>
      <dd>{rate(fps)} fps</dd>
      <dt>Length</dt>
      <dd>{(frames / fps).toFixed(2)} s</dd>
      <dt>Source</dt>
      <dd>
        {sourceFrames} frames at {rate(sourceFps)}/s
      </dd>
      <dt>Vertices</dt>
      <dd>{vertices}</dd>
    </dl>
  );
}

/** Memoised: the page re-renders on every frame of playback, this only when its props change. */
export const ClipFacts = memo(ClipFactsView);

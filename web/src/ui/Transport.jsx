// Play/Pause and the timeline with frame and time readouts.
function PlayIcon() {
  return <svg viewBox="0 0 16 16" width="16" height="16" aria-hidden="true"><path d="M4 2.5v11l9-5.5z" fill="currentColor" /></svg>;
}
function PauseIcon() {
  return <svg viewBox="0 0 16 16" width="16" height="16" aria-hidden="true"><path d="M3.5 2.5h3v11h-3zM9.5 2.5h3v11h-3z" fill="currentColor" /></svg>;
}

export function Transport({ frame, frameCount, fps, playing, onToggle, onSeek, disabled }) {
  const last = Math.max(0, frameCount - 1);
  const seconds = (f) => (fps > 0 ? f / fps : 0).toFixed(2);
  return (
    <div className="transport">
      <button type="button" className="play-button" onClick={onToggle} disabled={disabled}>
        {playing ? <PauseIcon /> : <PlayIcon />}
        <span>{playing ? 'Pause' : 'Play'}</span>
      </button>
      <input
        className="timeline"
        type="range"
        aria-label="Timeline"
        min={0}
        max={last}
        step={1}
        value={Math.min(frame, last)}
        disabled={disabled}
        aria-valuetext={`frame ${frame}, ${seconds(frame)} seconds`}
        onChange={(e) => onSeek(Number(e.target.value))}
        style={{ '--progress': `${last ? (100 * frame) / last : 0}%` }}
      />
      <div className="readout" aria-live="off">
        <span className="readout-frame" data-testid="frame-readout">
          Frame <strong>{frame}</strong><span className="dim"> / {last}</span>
        </span>
        <span className="readout-time" data-testid="time-readout">
          <strong>{seconds(frame)} s</strong><span className="dim"> / {seconds(last)} s</span>
        </span>
      </div>
    </div>
  );
}

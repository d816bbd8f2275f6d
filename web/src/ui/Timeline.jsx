// The transport: Play/Pause, step, loop, speed, and the timeline with its tracks: each Lv1
// window's state (pending, solving, solved), keyframe markers and posture-edit markers with
// their fade ranges, over the scrub slider ("Timeline"). |< and >| jump to the start and end,
// the diamonds to the previous/next keyframe or edit; the window strip scrubs when clicked.
// Under them, once a run has finished, the frames where the naive retarget breaks a contact,
// slides a foot or interpenetrates (one row each; the legend says how often the result does);
// before that the rows stand empty, and while the next run's are made the last run's stay (stale),
// so the view above never changes size for them.
// The play range: In / Out set it at the playhead (keys I, O), Clear drops it; it is drawn as a
// band over the tracks, and playback loops within it (usePlayback).
import { memo, useMemo } from 'react';
import { FrameField } from './FrameField.jsx';
import { markFrames, previousMark, nextMark } from '../model/timeline-marks.js';
import { BREAK_KINDS, runsOf } from '../model/naive-breaks.js';

function PlayIcon() {
  return (
    <svg viewBox="0 0 16 16" width="16" height="16" aria-hidden="true">
      <path d="M4 2.5v11l9-5.5z" fill="currentColor" />
    </svg>
  );
}
function MarkIcon({ back }) {
  const flip = back ? { transform: 'scaleX(-1)' } : undefined;
  return (
    <svg viewBox="0 0 16 16" width="14" height="14" aria-hidden="true" style={flip}>
      <path d="M2 3v10l6-5zM12 4l4 4-4 4-4-4z" fill="currentColor" />
    </svg>
  );
}
function StepIcon({ back }) {
  return (
    <svg
      viewBox="0 0 16 16"
      width="14"
      height="14"
      aria-hidden="true"
      style={back ? { transform: 'scaleX(-1)' } : undefined}
    >
      <path d="M3 3v10l7-5zM11 3h2v10h-2z" fill="currentColor" />
    </svg>
  );
}
function LoopIcon() {
  return (
    <svg viewBox="0 0 16 16" width="14" height="14" aria-hidden="true">
      <path
        d="M4 5h7V3l3 3-3 3V7H4v2H2V7a2 2 0 0 1 2-2zm8 6H5v2l-3-3 3-3v2h7V7h2v2a2 2 0 0 1-2 2z"
        fill="currentColor"
      />
    </svg>
  );
}
function PauseIcon() {
  return (
    <svg viewBox="0 0 16 16" width="16" height="16" aria-hidden="true">
      <path d="M3.5 2.5h3v11h-3zM9.5 2.5h3v11h-3z" fill="currentColor" />
    </svg>
  );
}

const SPEEDS = [0.25, 0.5, 1, 1.5, 2];

function pct(f, last) {
  return `${last > 0 ? (100 * f) / last : 0}%`;
}

/** An edit's range on the track (its fade in to its fade out, within the take) and its mark in it. */
function editStyles(e, last) {
  const from = Math.max(0, e.frame - e.fadeIn),
    to = Math.min(last, e.frame + e.fadeOut);
  return {
    range: { left: pct(from, last), width: `calc(${pct(to, last)} - ${pct(from, last)})` },
    mark: { left: `${(100 * Math.min(e.fadeIn, e.frame)) / Math.max(1, to - from)}%` },
  };
}

/** Pointer on the window strip -> the frame under it (press and drag scrubs). */
function scrubHandler(last, onSeek) {
  return (e) => {
    if (e.type === 'pointermove' && !(e.buttons & 1)) return;
    const r = e.currentTarget.getBoundingClientRect();
    if (r.width <= 0) return;
    const x = Math.min(1, Math.max(0, (e.clientX - r.left) / r.width));
    onSeek(Math.round(x * last));
  };
}

// Before a scene's first run has its marks: the rows, empty, so that the view above them keeps
// its size when the marks come (seconds after the solve on a long take)
const PENDING_BREAKS = Object.freeze({
  naive: Object.fromEntries(BREAK_KINDS.map(([kind]) => [kind, []])),
  result: null,
  stale: true,
  pending: true,
});

/** Where naive breaks the interaction: a row per kind, runs of frames as bars; counts in the legend below.
 * Memoised: its props change with the result, not with the frame. */
const BreakTracks = memo(function BreakTracks({ breaks, last, frameCount, scrub }) {
  // once per result, not per frame of playback
  const rows = useMemo(
    () =>
      BREAK_KINDS.map(([kind, words, help]) => {
        const flags = new Array(frameCount).fill(false);
        for (const f of breaks.naive[kind]) flags[f] = true;
        const mine = breaks.result?.[kind]?.length ?? null;
        return { kind, words, help, frames: breaks.naive[kind], runs: runsOf(flags), mine };
      }),
    [breaks, frameCount],
  );
  return (
    <div
      className={`break-tracks${breaks.stale ? ' stale' : ''}`}
      data-testid="naive-breaks"
      data-stale={breaks.stale ? 'true' : undefined}
      data-pending={breaks.pending ? 'true' : undefined}
      title={breaks.pending ? 'Measured once the solve has finished' : undefined}
    >
      <div className="break-rows" onPointerDown={scrub} onPointerMove={scrub}>
        {rows.map(({ kind, words, help, frames, runs, mine }) => (
          <div
            key={kind}
            className={`track break ${kind}`}
            data-kind={breaks.pending ? undefined : kind}
            data-frames={frames.join(',')}
            data-result-frames={mine ?? ''}
            title={breaks.pending ? undefined : `Naive ${words} on ${frames.length} frames: ${help}`}
          >
            {runs.map(([a, b]) => (
              <span
                key={a}
                className="break-run"
                style={{ left: pct(a, last), width: `max(2px, calc(${pct(b, last)} - ${pct(a, last)}))` }}
              />
            ))}
          </div>
        ))}
      </div>
      <p className="break-legend">
        <span className="dim">Naive</span>
        {rows.map(({ kind, words, frames, mine }) => (
          <span key={kind} className={`break-key ${kind}`}>
            <i aria-hidden="true" />
            {words}: {breaks.pending ? '…' : frames.length} frames
            {(mine !== null || breaks.pending) && <span className="dim"> (result {mine ?? '…'})</span>}
          </span>
        ))}
      </p>
    </div>
  );
});

export function Timeline({
  frame,
  frameCount,
  fps,
  playing,
  onToggle,
  onSeek,
  loop,
  onLoop,
  speed,
  onSpeed,
  range = { in: null, out: null },
  onSetIn,
  onSetOut,
  onClearRange,
  disabled,
  windows = [],
  windowState = null,
  solving = false,
  keyframes = [],
  edits = [],
  selectedEdit = null,
  frameState = 'original',
  breaks = null,
}) {
  const last = Math.max(0, frameCount - 1);
  const seconds = (f) => (fps > 0 ? f / fps : 0).toFixed(2);
  const solved = windowState ? windowState.reduce((n, s) => n + (s === 2 ? 1 : 0), 0) : 0;
  const marks = markFrames(keyframes, edits);
  const prevMark = previousMark(marks, frame),
    followingMark = nextMark(marks, frame);
  // one handler per timeline length: the memoised break rows do not re-render on every frame
  const scrub = useMemo(() => (disabled ? undefined : scrubHandler(last, onSeek)), [disabled, last, onSeek]);
  return (
    <div className="transport">
      <div className="transport-buttons">
        <button
          type="button"
          className="icon-button"
          aria-label="Go to start"
          title="Go to start (Home)"
          onClick={() => onSeek(0)}
          disabled={disabled}
        >
          <StepIcon back />
        </button>
        <button
          type="button"
          className="icon-button"
          aria-label="Previous keyframe or edit"
          title="Previous keyframe or edit ([)"
          onClick={() => onSeek(prevMark)}
          disabled={disabled || prevMark === null}
        >
          <MarkIcon back />
        </button>
        <button
          type="button"
          className="play-button"
          onClick={onToggle}
          disabled={disabled}
          title="Play / pause (Space)"
        >
          {playing ? <PauseIcon /> : <PlayIcon />}
          <span>{playing ? 'Pause' : 'Play'}</span>
        </button>
        <button
          type="button"
          className="icon-button"
          aria-label="Next keyframe or edit"
          title="Next keyframe or edit (])"
          onClick={() => onSeek(followingMark)}
          disabled={disabled || followingMark === null}
        >
          <MarkIcon />
        </button>
        <button
          type="button"
          className="icon-button"
          aria-label="Go to end"
          title="Go to end (End)"
          onClick={() => onSeek(last)}
          disabled={disabled}
        >
          <StepIcon />
        </button>
        <button
          type="button"
          className={`icon-button${loop ? ' on' : ''}`}
          aria-label="Loop"
          aria-pressed={loop}
          onClick={() => onLoop(!loop)}
        >
          <LoopIcon />
        </button>
        <select aria-label="Speed" value={speed} onChange={(e) => onSpeed(Number(e.target.value))}>
          {SPEEDS.map((s) => (
            <option key={s} value={s}>
              {s}×
            </option>
          ))}
        </select>
      </div>
      <div className="range-buttons" data-testid="play-range" data-in={range.in ?? ''} data-out={range.out ?? ''}>
        <button
          type="button"
          className={`icon-button${range.in !== null ? ' on' : ''}`}
          title="Set the play range's in at the playhead (I)"
          onClick={() => onSetIn?.(frame)}
          disabled={disabled}
        >
          In
        </button>
        <button
          type="button"
          className={`icon-button${range.out !== null ? ' on' : ''}`}
          title="Set the play range's out at the playhead (O)"
          onClick={() => onSetOut?.(frame)}
          disabled={disabled}
        >
          Out
        </button>
        <button
          type="button"
          className="icon-button"
          aria-label="Clear play range"
          title="Clear the play range: play the whole clip"
          onClick={onClearRange}
          disabled={disabled || (range.in === null && range.out === null)}
        >
          ×
        </button>
      </div>
      <div className="timeline-stack">
        <div className="tracks" aria-hidden="true">
          {(range.in !== null || range.out !== null) && (
            <div className="track range">
              <span
                className="play-range"
                style={{
                  left: pct(range.in ?? 0, last),
                  width: `calc(${pct(range.out ?? last, last)} - ${pct(range.in ?? 0, last)})`,
                }}
              />
            </div>
          )}
          <div
            className="track windows"
            data-testid="window-track"
            data-windows={windows.length}
            data-solved={solved}
            onPointerDown={scrub}
            onPointerMove={scrub}
          >
            {windows.map(([k0, k1], i) => {
              const state =
                windowState?.[i] === 2 ? 'solved' : windowState?.[i] === 1 && solving ? 'solving' : 'pending';
              return (
                <span
                  key={i}
                  className={`win ${state}`}
                  data-state={state}
                  style={{ left: pct(k0, last), width: `calc(${pct(k1, last)} - ${pct(k0, last)})` }}
                />
              );
            })}
          </div>
          <div className="track marks" data-testid="mark-track" data-marks={marks.join(',')}>
            {keyframes.map((k) => (
              <span key={k} className="keyframe" style={{ left: pct(k, last) }} />
            ))}
            {edits.map((e) => (
              <span
                key={e.id}
                className={`edit-range${e.id === selectedEdit ? ' selected' : ''}`}
                style={editStyles(e, last).range}
              >
                <i className="edit-mark" style={editStyles(e, last).mark} />
              </span>
            ))}
          </div>
        </div>
        {(breaks || !disabled) && (
          <BreakTracks breaks={breaks ?? PENDING_BREAKS} last={last} frameCount={frameCount} scrub={scrub} />
        )}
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
          style={{ '--progress': pct(frame, last) }}
        />
      </div>
      <div className="readout" aria-live="off">
        <span className="readout-frame" data-testid="frame-readout">
          Frame <FrameField frame={frame} last={last} onSeek={onSeek} disabled={disabled} />
          <span className="dim"> / {last}</span>
        </span>
        <span className="readout-time" data-testid="time-readout">
          <strong>{seconds(frame)} s</strong>
          <span className="dim"> / {seconds(last)} s</span>
        </span>
        <span className={`frame-state ${frameState}`} data-testid="frame-state" data-state={frameState}>
          {frameState === 'preview' ? 'Lv0 preview' : frameState === 'solved' ? 'Solved' : 'Original'}
        </span>
      </div>
    </div>
  );
}

// Playback clock: the current frame, playing or paused, seeking, loop, speed and the play range
// (in/out, each null when unset: the clip's start/end). Real time at the timeline's fps times
// speed; at the range's end it loops to its start or stops. Holds no scene data.
import { useCallback, useEffect, useLayoutEffect, useRef, useState } from 'react';

export function usePlayback({ fps = 30, frameCount = 0 } = {}) {
  const [frame, setFrame] = useState(0);
  const [playing, setPlaying] = useState(false);
  const [loop, setLoop] = useState(true);
  const [speed, setSpeed] = useState(1);
  const [origin, setOrigin] = useState(0); // bumps to restart the clock from the current frame
  const [range, setRange] = useState({ in: null, out: null });
  // the frame as the clock, seeks and the callbacks that read the playhead see it (frameRef is
  // also returned: a solve or an edit starts at the playhead without re-rendering on each frame)
  const frameRef = useRef(0);
  useLayoutEffect(() => {
    frameRef.current = frame;
  }, [frame]);

  // a shorter clip: back to its start (while rendering, so no frame past its end is shown)
  if (frame >= frameCount && frameCount > 0) setFrame(0);
  // nor a play range past its end
  if ((range.in ?? 0) >= Math.max(1, frameCount) || (range.out ?? 0) >= Math.max(1, frameCount))
    setRange({ in: null, out: null });
  const first = range.in ?? 0,
    last = range.out ?? Math.max(0, frameCount - 1);

  useEffect(() => {
    if (!playing || frameCount < 2 || !(fps > 0) || last <= first) return undefined;
    let startFrame = frameRef.current;
    if (startFrame < first || startFrame > last || (!loop && startFrame >= last)) startFrame = first;
    // A timer, not requestAnimationFrame: the clock keeps time even when frames are slow to
    // draw (software WebGL, a busy GPU); the viewer draws the newest frame when it can.
    const startTime = performance.now();
    let timer = 0;
    const tick = () => {
      let f = startFrame + Math.floor(((performance.now() - startTime) / 1000) * fps * speed);
      if (f > last) {
        if (!loop) {
          frameRef.current = last;
          setFrame(last);
          setPlaying(false);
          return;
        }
        f = first + ((f - first) % (last - first + 1));
      }
      if (f !== frameRef.current) {
        frameRef.current = f;
        setFrame(f);
      }
      timer = setTimeout(tick, Math.max(4, 1000 / (fps * speed) / 2));
    };
    timer = setTimeout(tick, 0);
    return () => clearTimeout(timer);
  }, [playing, fps, frameCount, origin, loop, speed, first, last]);

  const seek = useCallback(
    (f) => {
      const clamped = Math.max(0, Math.min(Math.max(0, frameCount - 1), Math.round(f)));
      frameRef.current = clamped;
      setFrame(clamped);
      setOrigin((o) => o + 1);
    },
    [frameCount],
  );

  const play = useCallback(() => setPlaying(true), []);
  const pause = useCallback(() => setPlaying(false), []);
  const toggle = useCallback(() => setPlaying((p) => !p), []);

  // in after out (or out before in) drops the other end
  const setIn = useCallback((f) => setRange((r) => ({ in: f, out: r.out !== null && r.out <= f ? null : r.out })), []);
  const setOut = useCallback((f) => setRange((r) => ({ in: r.in !== null && r.in >= f ? null : r.in, out: f })), []);
  const clearRange = useCallback(() => setRange({ in: null, out: null }), []);

  return {
    frame,
    frameRef,
    playing,
    play,
    pause,
    toggle,
    seek,
    loop,
    setLoop,
    speed,
    setSpeed,
    range,
    setIn,
    setOut,
    clearRange,
  };
}

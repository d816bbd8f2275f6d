// A callback that keeps one identity for the component's life and always calls the newest fn:
// for handlers rebuilt on every render (useExport's run, useShare's onShare) handed to memoised
// children, which would otherwise re-render on every frame of playback.
import { useCallback, useLayoutEffect, useRef } from 'react';

export function useLatestCallback(fn) {
  const latest = useRef(fn);
  useLayoutEffect(() => {
    latest.current = fn;
  });
  return useCallback((...args) => latest.current?.(...args), []);
}

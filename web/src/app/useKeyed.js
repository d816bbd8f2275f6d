// useKeyed(value, key): the value as it was when the key last changed. For values that are
// rebuilt on every render but mean the same while a key (a string, or a list compared item by
// item) stays: a memo or effect that lists the keyed value then reruns only when the key moves,
// and its dependency list is complete. React's "storing information from previous renders".
import { useCallback, useState } from 'react';

function sameKey(a, b) {
  if (Array.isArray(a) && Array.isArray(b)) return a.length === b.length && a.every((x, i) => Object.is(x, b[i]));
  return Object.is(a, b);
}

export function useKeyed(value, key) {
  const [held, setHeld] = useState(() => ({ key, value }));
  if (sameKey(held.key, key)) return held.value;
  setHeld({ key, value });
  return value;
}

/**
 * useKeyedState(initial, key): useState whose value goes back to `initial` when the key changes
 * (a new project, a new scene), reset while rendering instead of by an effect, so no render
 * shows the old value under the new key. The setter stays the same function.
 */
export function useKeyedState(initial, key) {
  const [held, setHeld] = useState(() => ({ key, value: initial }));
  const set = useCallback((v) => setHeld((h) => ({ key: h.key, value: typeof v === 'function' ? v(h.value) : v })), []);
  if (!sameKey(held.key, key)) {
    setHeld({ key, value: initial });
    return [initial, set];
  }
  return [held.value, set];
}

// Page-wide shortcuts, as animators know them from Blender, Maya and MotionBuilder: Space
// plays/pauses, arrows step a frame (Shift: 10), Home/End jump to the start/end (the play range's
// in/out when set), I and O set the in and out at the playhead, [ and ] to
// the previous/next keyframe or edit, Esc deselects the edited joint, F frames the selection (the
// selected joint, else both characters), Ctrl+Z undoes,
// Ctrl+Shift+Z (or Ctrl+Y) redoes. They win over a focused button, toggle or slider (which
// would otherwise click, flip or move and re-solve); text fields and selects keep their keys,
// and an open dialog all of them.
import { useEffect, useEffectEvent } from 'react';
import { previousMark, nextMark } from '../model/timeline-marks.js';

const TEXT_INPUT = /^(text|number|search|email|url|password|tel)$/;

function keepsKeys(t) {
  if (!(t instanceof HTMLElement)) return false;
  return (
    t.isContentEditable ||
    t.tagName === 'TEXTAREA' ||
    t.tagName === 'SELECT' ||
    (t.tagName === 'INPUT' && TEXT_INPUT.test(t.type))
  );
}

/** The transport action of a key, or null. */
function transportAction(e) {
  if (e.code === 'Space' || e.key === ' ') return { kind: 'toggle' };
  if (e.key === 'ArrowRight') return { kind: 'step', by: e.shiftKey ? 10 : 1 };
  if (e.key === 'ArrowLeft') return { kind: 'step', by: e.shiftKey ? -10 : -1 };
  if (e.key === 'Home') return { kind: 'start' };
  if (e.key === 'End') return { kind: 'end' };
  if (e.key === '[') return { kind: 'previousMark' };
  if (e.key === ']') return { kind: 'nextMark' };
  if (e.key === 'Escape') return { kind: 'deselect' };
  if (e.key === 'f' || e.key === 'F') return { kind: 'frameSelection' };
  if (e.key === 'i' || e.key === 'I') return { kind: 'setIn' };
  if (e.key === 'o' || e.key === 'O') return { kind: 'setOut' };
  return null;
}

/**
 * handlers: { onToggle, onStep, onSeek, onUndo, onRedo, onDeselect, onFrameSelection, onSetIn, onSetOut,
 * range (null or { in, out }), frame, frameCount, marks }; a missing handler leaves its key alone.
 */
export function useKeyboard(handlers) {
  // an effect event: it reads the newest values when a key comes, while the listeners stay put
  const onKey = useEffectEvent((e) => {
    const h = { range: null, frame: 0, frameCount: 0, marks: [], ...handlers };
    const t = e.target;
    if (e.defaultPrevented || e.altKey) return;
    if (document.querySelector('dialog[open]')) return; // a modal view (About) has the keys: Esc closes it
    const typing = keepsKeys(t);
    if (e.ctrlKey || e.metaKey) {
      if (typing) return;
      const k = e.key.toLowerCase();
      if (k === 'z' && !e.shiftKey) {
        e.preventDefault();
        h.onUndo?.();
      } else if ((k === 'z' && e.shiftKey) || k === 'y') {
        e.preventDefault();
        h.onRedo?.();
      }
      return;
    }
    if (typing) return;
    const a = transportAction(e);
    if (!a) return;
    // a focused button, checkbox or range input does not get the key as well
    e.preventDefault();
    e.stopPropagation();
    if (e.repeat && a.kind === 'toggle') return;
    const last = Math.max(0, h.frameCount - 1);
    if (a.kind === 'toggle') h.onToggle?.();
    else if (a.kind === 'step') h.onStep?.(a.by);
    else if (a.kind === 'start') h.onSeek?.(h.range?.in ?? 0);
    else if (a.kind === 'end') h.onSeek?.(h.range?.out ?? last);
    else if (a.kind === 'setIn') h.onSetIn?.(h.frame);
    else if (a.kind === 'setOut') h.onSetOut?.(h.frame);
    else if (a.kind === 'deselect') h.onDeselect?.();
    else if (a.kind === 'frameSelection') h.onFrameSelection?.();
    else {
      const to = a.kind === 'previousMark' ? previousMark(h.marks, h.frame) : nextMark(h.marks, h.frame);
      if (to !== null) h.onSeek?.(to);
    }
  });
  useEffect(() => {
    // Space clicks a focused button and flips a checkbox on key-up: that is refused too
    const onKeyUp = (e) => {
      if ((e.code === 'Space' || e.key === ' ') && !keepsKeys(e.target)) e.preventDefault();
    };
    // capture: before React's handlers and before the focused control acts
    const onKeyDown = (e) => onKey(e);
    window.addEventListener('keydown', onKeyDown, true);
    window.addEventListener('keyup', onKeyUp, true);
    return () => {
      window.removeEventListener('keydown', onKeyDown, true);
      window.removeEventListener('keyup', onKeyUp, true);
    };
  }, []);
}

// Page-wide shortcuts: Space plays/pauses, arrows step a frame (Shift: 10), Ctrl+Z undoes,
// Ctrl+Shift+Z (or Ctrl+Y) redoes. Not while typing in a text field.
import { useEffect } from 'react';

const TEXT_INPUT = /^(text|number|search|email|url|password)$/;

export function useKeyboard({ onToggle, onStep, onUndo, onRedo }) {
  useEffect(() => {
    const onKey = (e) => {
      const t = e.target;
      if (e.defaultPrevented || e.altKey) return;
      const typing = t instanceof HTMLElement && (t.isContentEditable || t.tagName === 'TEXTAREA' || (t.tagName === 'INPUT' && TEXT_INPUT.test(t.type)));
      if (e.ctrlKey || e.metaKey) {
        if (typing) return;
        const k = e.key.toLowerCase();
        if (k === 'z' && !e.shiftKey) { e.preventDefault(); onUndo?.(); }
        else if ((k === 'z' && e.shiftKey) || k === 'y') { e.preventDefault(); onRedo?.(); }
        return;
      }
      if (t instanceof HTMLElement && (typing || /^(INPUT|SELECT|BUTTON)$/.test(t.tagName))) return;
      if (e.code === 'Space') { e.preventDefault(); onToggle(); }
      else if (e.key === 'ArrowRight') { e.preventDefault(); onStep(e.shiftKey ? 10 : 1); }
      else if (e.key === 'ArrowLeft') { e.preventDefault(); onStep(e.shiftKey ? -10 : -1); }
    };
    window.addEventListener('keydown', onKey);
    return () => window.removeEventListener('keydown', onKey);
  }, [onToggle, onStep, onUndo, onRedo]);
}

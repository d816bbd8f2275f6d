// Page-wide shortcuts: Space plays/pauses, arrows step a frame (not while typing in a field).
import { useEffect } from 'react';

export function useKeyboard({ onToggle, onStep }) {
  useEffect(() => {
    const onKey = (e) => {
      const t = e.target;
      if (e.defaultPrevented || e.altKey || e.ctrlKey || e.metaKey) return;
      if (t instanceof HTMLElement && (t.isContentEditable || /^(INPUT|TEXTAREA|SELECT|BUTTON)$/.test(t.tagName))) return;
      if (e.code === 'Space') { e.preventDefault(); onToggle(); }
      else if (e.key === 'ArrowRight') { e.preventDefault(); onStep(e.shiftKey ? 10 : 1); }
      else if (e.key === 'ArrowLeft') { e.preventDefault(); onStep(e.shiftKey ? -10 : -1); }
    };
    window.addEventListener('keydown', onKey);
    return () => window.removeEventListener('keydown', onKey);
  }, [onToggle, onStep]);
}

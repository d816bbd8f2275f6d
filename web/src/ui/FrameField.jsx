// The frame counter, typed into: Enter seeks to a whole frame in 0..last; anything else is
// refused (the field shows the old frame again and says why). Esc or leaving the field drops
// what was typed.
import { useState } from 'react';

export function FrameField({ frame, last, onSeek, disabled }) {
  const [draft, setDraft] = useState(null); // the text while typing, null when showing the frame
  const [refused, setRefused] = useState(false);
  const commit = () => {
    const text = (draft ?? '').trim();
    const f = /^\d+$/.test(text) ? Number(text) : NaN;
    if (Number.isInteger(f) && f >= 0 && f <= last) {
      setRefused(false);
      onSeek(f);
    } else setRefused(true);
    setDraft(null);
  };
  return (
    <input
      className={`frame-field${refused ? ' refused' : ''}`}
      type="text"
      inputMode="numeric"
      aria-label="Frame"
      aria-invalid={refused}
      title={refused ? `A whole frame from 0 to ${last}` : 'Type a frame and press Enter'}
      value={draft ?? String(frame)}
      disabled={disabled}
      size={Math.max(3, String(last).length)}
      onChange={(e) => setDraft(e.target.value)}
      onKeyDown={(e) => {
        if (e.key === 'Enter') {
          e.preventDefault();
          commit();
        } else if (e.key === 'Escape') {
          setDraft(null);
          e.currentTarget.blur();
        }
      }}
      onBlur={() => setDraft(null)}
    />
  );
}

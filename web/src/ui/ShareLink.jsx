// The link of a share just made: a read-only field ("Share link"), "Copy link" beside it, and
// "Delete link" (the share's owner token is kept in this browser).
import { useEffect, useRef, useState } from 'react';

async function copyText(text, input) {
  try {
    await navigator.clipboard.writeText(text);
    return true;
  } catch {
    // no clipboard permission (or an insecure context): select the text and copy it the old way
    try {
      input?.select();
      return document.execCommand('copy');
    } catch {
      return false;
    }
  }
}

export function ShareLink({ link, onClose, onDelete }) {
  const inputRef = useRef(null);
  // 'Copied' | 'Copy failed: select the link and copy it', said of one link (a new link: nothing)
  const [said, setSaid] = useState({ link: null, text: null });
  const copied = said.link === link ? said.text : null;
  useEffect(() => {
    inputRef.current?.select();
  }, [link]);
  if (!link) return null;
  const copy = async () => {
    const ok = await copyText(link, inputRef.current);
    setSaid({ link, text: ok ? 'Copied' : 'Copy failed: select the link and copy it' });
  };
  return (
    <div className="share-link" data-testid="share-link">
      <label htmlFor="share-link-field">Share link</label>
      <input
        id="share-link-field"
        ref={inputRef}
        type="text"
        readOnly
        value={link}
        onFocus={(e) => e.target.select()}
      />
      <button type="button" className="small-button" onClick={copy}>
        Copy link
      </button>
      <span className="share-copied" role="status" aria-live="polite">
        {copied ?? ''}
      </span>
      <a className="dim" href={link} target="_blank" rel="noreferrer">
        Open
      </a>
      {onDelete && (
        <button type="button" className="small-button" onClick={onDelete}>
          Delete link
        </button>
      )}
      <button type="button" className="icon-button" aria-label="Close share link" onClick={onClose}>
        ✕
      </button>
    </div>
  );
}

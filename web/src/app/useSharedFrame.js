// A shared result opens at the frame it was shared from (`#frame=N` in its link, share-frame.js):
// once per shared project, as soon as its frames are known, the playhead goes there (clamped to
// the clip). A link without the fragment opens at frame 0, as links always did.
import { useEffect, useRef } from 'react';
import { frameOfLink } from './share-frame.js';

export function useSharedFrame({ project, frameCount, seek }) {
  const placed = useRef(null); // the project whose playhead was placed
  useEffect(() => {
    if (!project.share || frameCount < 1 || placed.current === project.id) return;
    placed.current = project.id;
    const f = frameOfLink(typeof window !== 'undefined' ? window.location.hash : '');
    if (f !== null) seek(Math.min(f, frameCount - 1));
  }, [project, frameCount, seek]);
}

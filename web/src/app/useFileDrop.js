// Dropping clips anywhere on the page opens them; `dragging` is true while files are held over
// the page (for the drop highlight). dragenter/dragleave fire for every child crossed, so the
// depth is counted rather than trusting the last event.
import { useCallback, useMemo, useRef, useState } from 'react';

const hasFiles = (e) => Array.from(e.dataTransfer?.types ?? []).includes('Files');

export function useFileDrop(onFiles) {
  const [dragging, setDragging] = useState(false);
  const depth = useRef(0);
  const end = useCallback(() => {
    depth.current = 0;
    setDragging(false);
  }, []);
  const handlers = useMemo(
    () => ({
      onDragEnter: (e) => {
        if (!hasFiles(e)) return;
        e.preventDefault();
        depth.current += 1;
        setDragging(true);
      },
      onDragLeave: (e) => {
        if (!hasFiles(e)) return;
        depth.current = Math.max(0, depth.current - 1);
        if (!depth.current) setDragging(false);
      },
      onDragOver: (e) => {
        e.preventDefault();
        if (e.dataTransfer) e.dataTransfer.dropEffect = 'copy';
      },
      onDrop: (e) => {
        e.preventDefault();
        end();
        onFiles(e.dataTransfer.files);
      },
    }),
    [onFiles, end],
  );
  return { dragging, handlers };
}

// "Share": makes a link for the finished result (share.js does the work). Pressed while a solve
// runs, it says so and makes the link as soon as the run has finished (or says why it cannot).
// Returns { onShare, task (progress while uploading), link, clearLink, onDelete (the link's "Delete link") }.
// The link names the playhead's frame when it is made (share-frame.js): it opens there.
import { useEffect, useEffectEvent, useRef, useState } from 'react';
import { deleteSharedLink, shareResult } from './share.js';
import { useKeyedState } from './useKeyed.js';
import { linkAtFrame } from './share-frame.js';

export function useShare({
  project,
  doc,
  live,
  targets,
  props = [],
  finished,
  solveUnderway,
  rt,
  setMessage,
  playheadRef,
}) {
  const [task, setTask] = useState(null); // progress task while uploading
  const [link, setLink] = useKeyedState(null, project.id); // a new project has no link yet
  const whenDone = useRef(false);
  const run = async () => {
    setLink(null);
    const since = performance.now();
    setTask({ label: 'Sharing', fraction: null, since });
    try {
      const { files, title, takes } = project;
      const r = await shareResult(
        { files, doc, live, title, takes, targets, props },
        { onStage: (label) => setTask({ label, fraction: null, since }) },
      );
      if (r.ok) {
        setLink(linkAtFrame(r.link, playheadRef?.current ?? 0));
        setMessage(null);
      } else setMessage({ tone: 'bad', text: r.message });
    } finally {
      setTask(null);
    }
  };
  const onShare = () => {
    if (task) return;
    if (finished) {
      whenDone.current = false;
      run();
      return;
    }
    if (solveUnderway) {
      whenDone.current = true;
      setMessage({ tone: 'wait', text: 'The solve is still running: the link is made as soon as it has finished.' });
      return;
    }
    setMessage({
      tone: 'bad',
      text: 'Only a finished result can be shared, and there is none (the solve failed or the solver is unavailable).',
    });
  };
  // a share asked for during a solve runs when it has finished, with the newest state
  const onSettled = useEffectEvent((done, phase) => {
    if (!whenDone.current) return;
    if (done) {
      whenDone.current = false;
      run();
    } else if (phase === 'error') {
      whenDone.current = false;
      setMessage({ tone: 'bad', text: `Could not share: the solve failed (${rt.error ?? 'unknown error'}).` });
    }
  });
  // eslint-disable-next-line react-hooks/set-state-in-effect -- the upload starts as the solve ends
  useEffect(() => onSettled(finished, rt.phase), [finished, rt.phase]);
  useEffect(() => {
    whenDone.current = false; // nor a share waiting for its solve
  }, [project.id]);
  const onDelete = async () => {
    const r = await deleteSharedLink(link);
    if (r.ok) setLink(null);
    setMessage({ tone: r.ok ? 'ok' : 'bad', text: r.message });
  };
  return { onShare, task, link, clearLink: () => setLink(null), onDelete };
}

// Opening clips: a file picker ("Open clips", BVH and FBX, several at once: one BVH per
// character) and the demo scene one click away. Dropping files anywhere on the page works too.
import { useId, useRef } from 'react';

export function OpenClips({ onFiles, onDemo }) {
  const id = useId();
  const input = useRef(null);
  return (
    <div className="open-clips">
      <label htmlFor={id} className="small-button file-button">
        Open clips
      </label>
      <input
        id={id}
        ref={input}
        type="file"
        multiple
        accept=".bvh,.fbx"
        className="visually-hidden"
        onChange={(e) => {
          onFiles(e.target.files);
          e.target.value = '';
        }}
      />
      <button type="button" className="small-button" onClick={onDemo}>
        Demo scene
      </button>
    </div>
  );
}

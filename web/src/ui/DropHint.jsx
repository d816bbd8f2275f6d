// First-use words: the pitch beside the brand, and what to do with one's own clips over the view:
// a card when nothing is open or files are held over the page (highlighted), else a one-line reminder.
export const DROP_HINT = 'Drop one BVH per performer (or one FBX with both) to retarget your own clips.';

export function DropHint({ empty, dragging }) {
  if (!empty && !dragging) {
    return (
      <p className="drop-reminder" data-testid="drop-hint" data-mode="reminder">
        {DROP_HINT}
      </p>
    );
  }
  return (
    <div
      className={`drop-hint${dragging ? ' dragging' : ''}`}
      data-testid="drop-hint"
      data-mode={dragging ? 'dragging' : 'empty'}
      role="note"
    >
      <strong>{dragging ? 'Drop the clips to open them' : 'No clips open'}</strong>
      <span>{DROP_HINT}</span>
      <span className="dim">Or press “Demo scene” to see a captured arm wrestle retargeted to new sizes.</span>
    </div>
  );
}

/** The one-line pitch beside the brand. */
export function Pitch() {
  return (
    <p className="pitch" data-testid="pitch">
      Retargets a close two-person motion capture to new body sizes, keeping their contacts.
    </p>
  );
}

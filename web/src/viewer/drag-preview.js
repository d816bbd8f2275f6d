// The figure shown while a joint is dragged, until the solve of the edit lands: the figure's
// pose at the drag's start with the joint on the pointer and its limb following (ik-preview.js).
// The viewer shows it on every move of the drag, keeps it after the release and clears it when
// new solved frames arrive or the playhead moves; frames arriving mid-drag are bent anew.
import { previewPose } from './ik-preview.js';

export function createDragPreview(figuresOf, requestRender) {
  let drag = null; // { character, joint, base: the motion's positions at the drag's start, position }

  function show({ character, joint, position }) {
    const fig = figuresOf()[character];
    if (!fig) return;
    if (!drag || drag.character !== character || drag.joint !== joint)
      drag = { character, joint, base: fig.framePositions() };
    drag.position = position;
    fig.setPose(previewPose(drag.base, fig.parents, joint, position));
    requestRender();
  }

  function clear() {
    drag = null;
    for (const f of figuresOf()) if (f.posed) f.setPose(null);
  }

  return {
    show,
    clear,
    /** After new frames under a drag still in hand: the preview bends the new pose. */
    rebase() {
      if (!drag) return;
      const last = drag;
      drag = null;
      show(last);
    },
    /** New figures: nothing of the old ones is kept. */
    forget() {
      drag = null;
    },
  };
}

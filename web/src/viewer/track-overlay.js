// What the viewer's per-frame overlays (collision capsules, plant rings, balance) share: the
// vertex track { count, positionsAt }, the floor height, the frame and visibility, and the handle
// the viewer drives them through. Each overlay gives draw(positions | null): the track's positions
// at the frame (metres, x y z per vertex), or null when there is no track or the overlay is hidden.
export function trackOverlay(object, draw) {
  const at = { track: null, floorY: 0, frame: 0 };
  let scratch = new Float64Array(0);
  function update() {
    const t = at.track;
    if (!t || !object.visible) return draw(null);
    if (scratch.length !== 3 * t.count) scratch = new Float64Array(3 * t.count);
    return draw(t.positionsAt(at.frame, scratch));
  }
  /** The handle: setTrack, setFrame, setVisible, count (what is drawn), with the overlay's own setters. */
  function handle({ count, ...own }) {
    return {
      object,
      setTrack(t, floor = 0) {
        at.track = t;
        at.floorY = floor;
        update();
      },
      setFrame(f) {
        at.frame = f;
        update();
      },
      setVisible(on) {
        object.visible = !!on;
        update();
      },
      get count() {
        return object.visible ? count() : 0;
      },
      ...own,
    };
  }
  return { at, update, handle };
}

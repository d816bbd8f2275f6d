// The performers' target characters in the view: per character an optional skinned figure
// (skinned-figure.js) that plays the motion fitted onto the rig, and an optional translucent
// ghost of the rig's rest pose placed over the capture (with the mapped chains coloured), drawn
// beside the capsules (to check the mapping and the alignment), not over the target playing.
// When the "targets" layer is on, a character whose target plays is drawn as its target and
// its capsule figure is hidden; off, the capsules are back (one click away).
import * as THREE from 'three';
import { createSkinnedFigure } from './skinned-figure.js';
import { createCapsuleFigure } from './capsule-figure.js';

export function createTargetLayer() {
  const object = new THREE.Group();
  object.name = 'targets';
  const ghostGroup = new THREE.Group();
  object.add(ghostGroup);
  let figures = []; // per character: skinned figure | null
  let ghosts = []; // per character: capsule figure | null
  let showTargets = true,
    showGhosts = true,
    frame = 0;

  const clearAll = (list, group) =>
    list.forEach((f) => {
      if (f) {
        group.remove(f.object);
        f.dispose();
      }
    });

  return {
    object,
    /** [{ name, color, joints, mesh } | null] per character. */
    setTargets(list) {
      clearAll(figures, object);
      figures = (list ?? []).map((t) => (t ? createSkinnedFigure(t) : null));
      figures.forEach((f) => {
        if (f) {
          object.add(f.object);
          f.setFrame(frame);
        }
      });
      this.apply();
    },
    /** [motion | null] per character (skinned-figure.js setMotion). */
    setMotions(list) {
      figures.forEach((f, i) => f?.setMotion(list?.[i] ?? null));
      this.apply();
    },
    /** [{ name, jointNames, parents, positions (3J, one pose), colors } | null] per character. */
    setGhosts(list) {
      clearAll(ghosts, ghostGroup);
      ghosts = (list ?? []).map((g) => {
        if (!g) return null;
        const fig = createCapsuleFigure(
          { ...g, color: '#d9dee8', frames: g.positions, frameCount: 1 },
          { opacity: 0.45, castShadow: false },
        );
        fig.setJointColors(g.colors ?? null);
        return fig;
      });
      ghosts.forEach((g) => {
        if (g) ghostGroup.add(g.object);
      });
      this.apply();
    },
    setLayers({ targets, restGhost }) {
      if (targets !== undefined) showTargets = !!targets;
      if (restGhost !== undefined) showGhosts = !!restGhost;
      this.apply();
    },
    setFrame(f) {
      frame = f;
      figures.forEach((x) => x?.setFrame(f));
    },
    /** Is character i drawn as its target now (its capsules are then hidden)? */
    replaces(i) {
      return showTargets && !!figures[i]?.playing;
    },
    apply() {
      figures.forEach((f, i) => f?.setVisible(this.replaces(i)));
      ghosts.forEach((g, i) => g?.setVisible(showGhosts && !this.replaces(i)));
    },
    screenBox(i, camera, canvas) {
      return this.replaces(i) ? figures[i].screenBox(camera, canvas) : null;
    },
    bounds(i) {
      return figures[i]?.playing ? figures[i].bounds() : null;
    },
    info() {
      const shown = figures.map((_, i) => this.replaces(i));
      return {
        targets: shown.filter(Boolean).length,
        skinned: figures.filter((f, i) => f?.hasMesh && shown[i]).length,
        targetGhosts: ghosts.filter((g, i) => g && showGhosts && !shown[i]).length,
      };
    },
    dispose() {
      clearAll(figures, object);
      clearAll(ghosts, ghostGroup);
      figures = [];
      ghosts = [];
    },
  };
}

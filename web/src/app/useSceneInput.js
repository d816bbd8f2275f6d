// Clips + the document's units, offsets and scales -> the edited scene -> the solver input (the
// timeline runs on solver frames), and what the panels and the viewer read of them: names,
// colours, joint names, the collision capsules at the document's scales, the bodies for balance.
import { useMemo } from 'react';
import { characterColor } from './colors.js';
import { editedScene } from '../editor/edited-scene.js';
import { sceneKey } from '../../../core/editor/document.js';
import { buildSolverInput } from '../../../core/solver/solver-input.js';
import { SEGMENTS } from '../../../core/solver/body-model.js';

export const SOLVER_FPS = 30;

export function useSceneInput({ characters, doc, targets, props }) {
  const geometryKey = doc ? sceneKey(doc) : '';
  const docCharacters = doc?.characters;
  const scene = useMemo(
    () => (docCharacters && characters ? { ...editedScene(characters, docCharacters), props } : null),
    // by geometryKey: a scale or a setting changes the document, not the scene
    [characters, geometryKey, props], // eslint-disable-line react-hooks/exhaustive-deps
  );
  const input = useMemo(() => (scene ? buildSolverInput(scene, { fps: SOLVER_FPS, targets }) : null), [scene, targets]);
  const names = useMemo(() => docCharacters?.map((c) => c.name) ?? [], [docCharacters]);
  const colors = useMemo(() => (scene ? scene.characters.map((_, i) => characterColor(i)) : []), [scene]);
  const jointNames = useMemo(() => scene?.characters.map((c) => c.joints.map((j) => j.name)) ?? [], [scene]);
  const bones = useMemo(
    () =>
      input && docCharacters
        ? input.bones.map((b) => ({
            a: b.a,
            b: b.b,
            character: b.character,
            radius:
              b.radius *
              (docCharacters[b.character]?.scale ?? 1) *
              (docCharacters[b.character]?.segmentScale[SEGMENTS[b.segment]] ?? 1),
          }))
        : [],
    [input, docCharacters],
  );
  const bodies = useMemo(
    () =>
      input
        ? input.characters.map((ch, c) => ({
            color: colors[c],
            bones: input.bones.filter((b) => b.character === c),
            feet: ch.feet.flatMap((f) => [f.ankle, f.toe]).filter((v) => v >= 0),
          }))
        : [],
    [input, colors],
  );
  return { scene, input, names, colors, jointNames, bones, bodies };
}

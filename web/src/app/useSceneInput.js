// Clips + the document's units, offsets and scales -> the edited scene -> the solver input (the
// timeline runs on solver frames), and what the panels and the viewer read of them: names,
// colours, joint names, the collision capsules at the document's scales, the bodies for balance.
// The input of a scene without props or rig targets is built in the take worker
// (solver-input-client.js): until it is there, the last pair built of the same clips stays (a new
// offset or unit), else scene and input are both null (the editor shows no scene, as before a first
// one), so they always match. `inputClient` is that worker's handle.
import { useEffect, useMemo, useState } from 'react';
import { buildsInWorker, createSolverInputClient } from './solver-input-client.js';
import { characterColor } from './colors.js';
import { useKeyed } from './useKeyed.js';
import { editedScene } from '../editor/edited-scene.js';
import { sceneKey } from '../../../core/editor/document.js';
import { buildSolverInput } from '../../../core/solver/solver-input.js';
import { SEGMENTS } from '../../../core/solver/body-model.js';

export const SOLVER_FPS = 30;

export function useSceneInput({ characters, doc, targets, props }) {
  const geometryKey = doc ? sceneKey(doc) : '';
  const docCharacters = doc?.characters;
  // the document's characters as of their last unit or offset change (sceneKey): a scale or a
  // setting changes the document, not the scene (editedScene reads units and offsets alone)
  const sceneCharacters = useKeyed(docCharacters, geometryKey);
  const edited = useMemo(
    () => (sceneCharacters && characters ? { ...editedScene(characters, sceneCharacters), props } : null),
    [characters, sceneCharacters, props],
  );
  const [client] = useState(() => (typeof Worker !== 'undefined' ? createSolverInputClient() : null));
  useEffect(() => () => client?.dispose(), [client]);
  const inWorker = !!client && buildsInWorker(edited, targets);
  const here = useMemo(
    () => (edited && !inWorker ? buildSolverInput(edited, { fps: SOLVER_FPS, targets }) : null),
    [edited, targets, inWorker],
  );
  const [built, setBuilt] = useState(null); // { characters, scene, input } from the worker
  useEffect(() => {
    if (!inWorker) return undefined;
    let current = true;
    client
      .build(edited, SOLVER_FPS)
      .catch(() => buildSolverInput(edited, { fps: SOLVER_FPS })) // the worker failed: here, as before
      .then((input) => current && setBuilt({ characters, scene: edited, input }))
      .catch((e) => console.error('the solver input could not be built', e));
    return () => {
      current = false;
    };
  }, [client, edited, inWorker, characters]);
  // an input the page stops showing is let go in the worker (requests made with it came before)
  useEffect(() => () => built && client?.release(built.input), [client, built]);
  const fromWorker = inWorker && (built?.scene === edited || built?.characters === characters) ? built : null;
  const scene = inWorker ? (fromWorker?.scene ?? null) : edited;
  const input = inWorker ? (fromWorker?.input ?? null) : here;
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
  return { scene, input, names, colors, jointNames, bones, bodies, inputClient: client };
}

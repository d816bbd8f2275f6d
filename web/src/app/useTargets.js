// The performers' target characters (issue #11): loading a rig file per performer (read and
// auto-mapped in the rig worker), editing the mapping, and the motion fitted onto each rig
// (the naive rotation copy at once, the solved motion when a run has finished; both in the
// worker, with progress). Pure state changes live in targets.js; this hook owns the async
// work and the messages. A file that cannot be a target says why and changes nothing.
import { useCallback, useEffect, useMemo, useState } from 'react';
import { getRigClient } from '../rig/rig-client.js';
import { useKeyed, useKeyedState } from './useKeyed.js';
import { hasOwnProportions } from '../../../core/rig/solve-defaults.js';

const NO_MOTIONS = [];
import {
  alignedRestPose,
  chainColors,
  mappingFromShare,
  solverTargets,
  sourceOfCharacter,
  targetsKey,
  withHandEdits,
  withMapping,
} from '../model/targets.js';

let nextKey = 1;
const SLOW_MS = 500; // progress is shown for work that takes longer than this (ProgressBar)

/** Reads one rig file into a target for `character` (throws with the reader's or mapper's message). */
export async function readTarget(file, bytes, character, sharedMapping = null) {
  const key = `rig${nextKey++}`;
  const rc = getRigClient();
  const { rig, mapping, mapError } = await rc.read(key, bytes, file, sourceOfCharacter(character));
  if (mapError) {
    rc.drop(key);
    throw new Error(`${file}: ${mapError}; the performer keeps its scaled copy`);
  }
  const edited = sharedMapping ? mappingFromShare(mapping, sharedMapping) : mapping;
  return withMapping({ key, file, bytes, rig, auto: mapping }, character, edited);
}

/**
 * useTargets({ project, setMessage, mappings, dispatch }) -> { targets, solver (buildSolverInput's
 * targets), key, load(c, File), clear(c), edit(c, joint, source), reset(c), task (progress) }.
 * The rigs loaded live here; the mapping entries changed by hand live in the editor document
 * (mappings, changed through dispatch), so they undo and redo like any other change.
 */
export function useTargets({ project, setMessage, mappings = null, dispatch }) {
  const [state, setState] = useState({ projectId: -1, targets: [] });
  const [task, setTask] = useState(null);
  const characters = project.characters;
  const loaded = useMemo(
    () => (state.projectId === project.id ? state.targets : (characters ?? []).map(() => null)),
    [state, project.id, characters],
  );
  const targets = useMemo(
    () => loaded.map((t, c) => withHandEdits(t, characters?.[c], mappings?.[c])),
    [loaded, characters, mappings],
  );
  const setTargets = useCallback(
    (fn) =>
      setState((s) => {
        const base = s.projectId === project.id ? s.targets : (characters ?? []).map(() => null);
        return { projectId: project.id, targets: fn(base) };
      }),
    [project.id, characters],
  );

  // a share brings its rigs and mappings: read them as a fresh load would
  useEffect(() => {
    const shared = project.share?.targets;
    if (!characters || !shared?.some(Boolean)) return undefined;
    let alive = true;
    const since = performance.now();
    // eslint-disable-next-line react-hooks/set-state-in-effect -- the progress of the reading started here
    setTask({ label: 'Reading the shared characters', fraction: null, since });
    Promise.all(
      shared.map((s, c) =>
        s && characters[c]
          ? readTarget(s.file, s.bytes, characters[c], s.mapping).catch((e) => ({ error: e.message }))
          : null,
      ),
    )
      .then((list) => {
        if (!alive) return;
        const bad = list.filter((t) => t?.error).map((t) => t.error);
        if (bad.length) setMessage({ tone: 'bad', text: `A shared character could not be read: ${bad.join('; ')}` });
        setState({ projectId: project.id, targets: list.map((t) => (t && !t.error ? t : null)) });
      })
      .finally(() => {
        if (alive) setTask(null);
      });
    return () => {
      alive = false;
    };
  }, [project.id, project.share, characters, setMessage]); // all three change with the project

  const load = useCallback(
    async (c, file) => {
      if (!file || !characters?.[c]) return;
      setTask({ label: `Reading ${file.name}`, fraction: null, since: performance.now() });
      try {
        const bytes = new Uint8Array(await file.arrayBuffer());
        const t = await readTarget(file.name, bytes, characters[c]);
        setTargets((list) => list.map((x, i) => (i === c ? t : x)));
        const warn = t.rig.warnings?.length ? ` (${t.rig.warnings.join('; ')})` : '';
        const broken = t.mappingError ? ` The mapping needs fixing: ${t.mappingError}` : '';
        const what = `${t.rig.joints.length} joints${t.rig.mesh ? ', skinned mesh' : ', no mesh'}`;
        setMessage({ tone: warn || broken ? 'bad' : 'ok', text: `${file.name}: ${what}${warn}.${broken}` });
      } catch (e) {
        setMessage({ tone: 'bad', text: e?.message ?? String(e) });
      } finally {
        setTask(null);
      }
    },
    [characters, setTargets, setMessage],
  );

  const clear = useCallback(
    (c) => {
      setTargets((list) =>
        list.map((x, i) => {
          if (i === c && x) getRigClient().drop(x.key);
          return i === c ? null : x;
        }),
      );
    },
    [setTargets],
  );
  const edit = useCallback(
    (c, joint, source) => {
      const rig = loaded[c]?.key;
      if (rig) dispatch({ type: 'mapJoint', character: c, rig, joint, source });
    },
    [loaded, dispatch],
  );
  // back to the automatic mapping: the hand edits go (one undo step) and the loaded mapping is the auto one
  const reset = useCallback(
    (c) => {
      dispatch({ type: 'resetMapping', character: c });
      setTargets((list) => list.map((x, i) => (i === c && x ? withMapping(x, characters[c], x.auto) : x)));
    },
    [dispatch, setTargets, characters],
  );

  const key = targetsKey(targets);
  // a new list only when what the solver gets changes (key), not on every edit that keeps it
  const keyed = useKeyed(targets, key);
  const solver = useMemo(() => solverTargets(keyed), [keyed]);
  // one object while nothing changes (the characters panel is memoised on it)
  return useMemo(
    () => ({ targets, solver, key, load, clear, edit, reset, task }),
    [targets, solver, key, load, clear, edit, reset, task],
  );
}

/**
 * useTargetMotions({ targets, key, scene, input, live, finished, scales, setMessage }) -> { motions:
 * per character { naive, solved } | null, task }: the naive rotation copy for the solver input as
 * soon as a mapping is usable, the solved motion once a run has finished; scales ({ scale,
 * segmentScale } per character, the solver settings') grow the rig's bones as the solver's targets;
 * limbIK puts the rigs' wrists and ankles on the solved ones (rigMotion's two-bone IK).
 */
export function useTargetMotions({ targets, key, scene, input, live, finished, scales, limbIK, setMessage }) {
  const [motions, setMotions] = useKeyedState(NO_MOTIONS, !!(scene && input));
  const [task, setTask] = useState(null);
  const solvedKey = finished && live ? live : null;
  // the targets by their key, the scales by value (a new settings object each render)
  const keyedTargets = useKeyed(targets, key);
  const keyedScales = useKeyed(scales, JSON.stringify(scales));
  useEffect(() => {
    const targets = keyedTargets,
      scales = keyedScales;
    if (!scene || !input) return undefined;
    let alive = true;
    const since = performance.now();
    const jobs = targets.map(async (t, c) => {
      if (!t?.targetToSource) return null;
      const fields = {
        character: scene.characters[c],
        targetToSource: t.targetToSource,
        jointToVertex: input.vertexInfo.jointToVertex[c],
        frames: input.frames,
        frameMap: input.frameMap,
        vertices: input.vertices,
        floorY: input.floorY,
        scale: scales?.scale[c] ?? 1,
        segmentScale: scales?.segmentScale[c] ?? {},
        limbIK,
      };
      const onProgress = (fraction) => {
        if (!alive || performance.now() - since < SLOW_MS || fraction >= 1) return;
        setTask({ label: `Fitting the motion onto ${t.rig.name}`, fraction, since });
      };
      const rc = getRigClient();
      const naive = await rc.motion(t.key, fields, { onProgress });
      // the foot lock on a rig of other proportions than the capture's, as the CLI (core/rig/pose.js)
      const plants = hasOwnProportions(input.bones.filter((b) => b.character === c)) ? solvedKey?.report?.plants : null;
      const lock = plants ? { plants, solverFrameMap: input.frameMap } : {};
      const solved = solvedKey
        ? await rc.motion(t.key, { ...fields, ...lock, positions: solvedKey.positions }, { onProgress })
        : null;
      return { naive, solved };
    });
    Promise.all(jobs)
      .then(
        (m) => {
          if (alive) setMotions(Object.assign(m, { limbIK }));
        },
        (e) => {
          if (alive)
            setMessage({ tone: 'bad', text: `Could not fit the motion onto the character: ${e?.message ?? e}` });
        },
      )
      .finally(() => {
        if (alive) setTask((x) => (x?.label?.startsWith('Fitting') ? null : x));
      });
    return () => {
      alive = false;
    };
  }, [scene, input, keyedTargets, solvedKey, keyedScales, limbIK, setMessage, setMotions]);

  const shown = scene && input ? motions : NO_MOTIONS; // none without a scene, and none kept from before it
  return { motions: shown, task, limbIK: !!shown.limbIK }; // limbIK: what the motions shown were fitted with
}

/** window.duetSolveInput.lengthScales(c): [{ name, lengthScale }] per bone, the length targets the solver was given. */
export function useSolveInputProbe(input, scene) {
  useEffect(() => {
    window.duetSolveInput = {
      lengthScales: (c) =>
        input && scene
          ? input.bones
              .filter((b) => b.character === c)
              .map((b) => ({ name: scene.characters[c].joints[b.joint].name, lengthScale: b.lengthScale }))
          : null,
    };
    return () => {
      delete window.duetSolveInput;
    };
  }, [input, scene]);
}

/** chainColors reduced to the chain of target joint `joint` (its colour; nothing when it is unmapped). */
function hoveredChain(target, all, joint) {
  const t = target.rig.joints.findIndex((j) => j.name === joint);
  const color = t >= 0 ? all.target[t] : null;
  const keep = (list) => list.map((x) => (color && x === color ? x : null));
  return { target: keep(all.target), source: keep(all.source) };
}

/**
 * What the viewer draws of the targets: { targets (skeleton + mesh per character), motions (the
 * solved motion, or the naive copy when layers.naive), ghosts (rest poses over the capture),
 * sourceColors (mapped chains on the capture figures) }.
 */
export function useTargetView({ targets, scene, figures, motions, layers, colors, floorY, hover = null }) {
  // by rig: a mapping edit keeps the rig (and the mesh drawn)
  const rigs = useKeyed(targets, targets.map((t) => t?.key ?? '-').join('|'));
  const view = useMemo(
    () =>
      rigs.map((t, c) =>
        t
          ? {
              name: t.rig.name,
              color: colors[c] ?? '#9aa7b8',
              mesh: t.rig.mesh,
              joints: t.rig.joints.map((j) => ({
                name: j.name,
                parent: j.parent,
                position: j.restLocal.position,
                quaternion: j.restLocal.quaternion,
              })),
            }
          : null,
      ),
    [rigs, colors],
  );
  // a mapping row under the pointer: only its chain keeps its colour on that performer's two skeletons
  const chains = useMemo(
    () =>
      targets.map((t, c) => {
        if (!t || !scene) return null;
        const all = chainColors(t, scene.characters[c]);
        return hover?.character === c ? hoveredChain(t, all, hover.joint) : all;
      }),
    [targets, scene, hover],
  );
  const ghosts = useMemo(
    () =>
      targets.map((t, c) => {
        if (!t || !scene || !figures[c]) return null;
        const J = scene.characters[c].joints.length;
        return {
          name: `${t.rig.name}-rest`,
          jointNames: t.rig.joints.map((j) => j.name),
          parents: Int32Array.from(t.rig.joints, (j) => j.parent),
          positions: alignedRestPose(t, scene.characters[c], figures[c].firstFrame.subarray(0, 3 * J), floorY),
          colors: layers.chains ? chains[c]?.target : null,
        };
      }),
    [targets, scene, figures, floorY, layers.chains, chains],
  );
  const shown = useMemo(
    () =>
      targets.map((t, c) => {
        const m = motions[c];
        if (!t || !m) return null;
        return layers.naive ? m.naive : m.solved;
      }),
    [targets, motions, layers.naive],
  );
  const sourceColors = useMemo(
    () => (layers.chains ? chains.map((x) => x?.source ?? null) : null),
    [chains, layers.chains],
  );
  return { targets: view, motions: shown, ghosts, sourceColors };
}

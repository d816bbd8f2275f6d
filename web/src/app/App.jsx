// The editor page. State lives here and in small hooks, and flows one way:
// clips (useProject) + the editor document (useEditorDoc, undo/redo) -> edited scene ->
// solver input -> retarget session (useRetarget, streams the live result) -> viewer,
// timeline, measures and export. A shared result (/s/<id>) rebuilds its document and shows
// the stored positions and report as they are (nothing is solved) until "Re-solve" or a change.
import { useCallback, useEffect, useEffectEvent, useMemo, useRef, useState } from 'react';
import { useProject } from './useProject.js';
import { useEditorDoc } from './useEditorDoc.js';
import { usePlayback } from './usePlayback.js';
import { useSolver } from './useSolver.js';
import { useRetarget } from './useRetarget.js';
import { useMeshEdges } from './useMeshEdges.js';
import { useKeyboard } from './useKeyboard.js';
import { useFileDrop } from './useFileDrop.js';
import { useKeyed } from './useKeyed.js';
import { markFrames } from './timeline-marks.js';
import { viewerFigures, jointFrames, vertexTrack } from './display-track.js';
import { iterationSeries, keyframeCounts } from './measures.js';
import { useExport } from './useExport.js';
import { useTargets, useTargetMotions, useTargetView, useSolveInputProbe } from './useTargets.js';
import { useShare } from './useShare.js';
import { useProps } from './useProps.js';
import { solvedPropPoses } from '../../../core/solver/export-props.js';
import { PropsPanel } from '../ui/PropsPanel.jsx';
import { characterColor } from './colors.js';
import { editedScene } from '../editor/edited-scene.js';
import { initialDocument, documentFromShare, sceneKey, solverSettings } from '../../../core/editor/document.js';
import { buildSolverInput } from '../../../core/solver/solver-input.js';
import { SEGMENTS } from '../../../core/solver/body-model.js';
import { Viewport } from '../ui/Viewport.jsx';
import { Timeline } from '../ui/Timeline.jsx';
import { StatusLine } from '../ui/StatusLine.jsx';
import { Toggle } from '../ui/Toggle.jsx';
import { Panel } from '../ui/Panel.jsx';
import { ScenePanel } from '../ui/ScenePanel.jsx';
import { SolverPanel } from '../ui/SolverPanel.jsx';
import { EditsPanel } from '../ui/EditsPanel.jsx';
import { MeasuresPanel } from '../ui/MeasuresPanel.jsx';
import { ProgressBar } from '../ui/ProgressBar.jsx';
import { OpenClips } from '../ui/OpenClips.jsx';
import { TakePicker } from '../ui/TakePicker.jsx';
import { MessageBar } from '../ui/MessageBar.jsx';
import { ShareLink } from '../ui/ShareLink.jsx';
import { TargetPanel } from '../ui/TargetPanel.jsx';
import { TargetToggles } from '../ui/TargetToggles.jsx';
import { DropHint, Pitch } from '../ui/DropHint.jsx';

const SOLVER_FPS = 30;
const NO_EDITS = [];
const NO_LAYERS = {
  mesh: false, ghost: false, capsules: false, plants: false, balance: false,
  targets: true, naive: false, restGhost: true, chains: true, limbIK: false, // the performers' own characters
};
const holdKeyOf = (doc) => `${sceneKey(doc)}#${JSON.stringify(solverSettings(doc))}`;

/** A share's stored result as a finished live result, when it fits the solver input. */
function storedLive(share, input) {
  const r = share?.result;
  if (!r || !input || r.frames !== input.frames || r.vertices !== input.vertices
    || r.positions.length !== input.frames * input.vertices * 3) return null;
  const windows = Array.isArray(share.run?.windows) ? share.run.windows : [];
  return {
    job: 0, stored: true, frames: r.frames, vertices: r.vertices, positions: r.positions,
    frameState: new Uint8Array(r.frames).fill(2), windows, windowState: new Uint8Array(windows.length).fill(2),
    keyframes: Array.isArray(share.run?.keyframes) ? share.run.keyframes : [], report: share.run?.report ?? null,
    error: null, timing: { lv0Ms: null, firstWindowMs: null, doneMs: null },
  };
}

export default function App() {
  const { project, message, setMessage, busy, loadDemo, openFiles, chooseTake } = useProject();
  const drop = useFileDrop(openFiles);
  const editor = useEditorDoc();
  const { reset } = editor;
  const solver = useSolver();
  const tg = useTargets({ project, setMessage }); // the performers' own characters (issue #11)
  const pr = useProps({ project, setMessage }); // props (issue #18)

  // A new project starts a fresh document (and undo history); a shared one rebuilds the
  // share's document and holds its stored result (no solve) until Re-solve or a change.
  const [hold, setHold] = useState(null); // { projectId, key } while the stored result is shown
  useEffect(() => {
    if (!project.characters) return;
    const fresh = () => initialDocument({ characters: project.characters }, project.id, { scales: project.scales });
    let d = fresh();
    if (project.share) {
      try { d = documentFromShare({ characters: project.characters }, project.share.doc, project.id); } catch (e) {
        setMessage({ tone: 'bad', text: `The shared document does not fit its clips (${e?.message ?? e}); opened them with the defaults.` });
      }
    }
    reset(d);
    setHold(project.share?.result ? { projectId: project.id, key: holdKeyOf(d) } : null);
  }, [project.id, project.characters, project.share, project.scales, reset, setMessage]);
  const doc = editor.doc && editor.doc.projectId === project.id ? editor.doc : null;
  const docKey = doc ? holdKeyOf(doc) : '';
  const holding = !!(hold && doc && hold.projectId === project.id && hold.key === docKey);
  // any change of the scene geometry or the settings lets go of the stored result
  useEffect(() => { if (hold && doc && hold.projectId === project.id && hold.key !== docKey) setHold(null); }, [hold, doc, docKey, project.id]);

  // clips + units/offsets -> scene -> solver input (the timeline runs on solver frames)
  const docCharacters = useKeyed(doc?.characters ?? null, doc ? sceneKey(doc) : '');
  const scene = useMemo(
    () => (docCharacters && project.characters
      ? { ...editedScene(project.characters, docCharacters), props: pr.props } : null),
    [project.characters, docCharacters, pr.props],
  );
  const input = useMemo(() => (scene ? buildSolverInput(scene, { fps: SOLVER_FPS, targets: tg.solver }) : null),
    [scene, tg.solver]);
  const names = useMemo(() => doc?.characters.map((c) => c.name) ?? [], [doc]);
  const colors = useMemo(() => (scene ? scene.characters.map((_, i) => characterColor(i)) : []), [scene]);

  const frameCount = input?.frames ?? 0;
  const fps = input?.fps ?? SOLVER_FPS;
  const playback = usePlayback({ fps, frameCount });
  const playheadRef = useRef(0);
  playheadRef.current = playback.frame;

  const settings = useMemo(() => (doc ? solverSettings(doc) : null), [doc]);
  const rt = useRetarget({ solver, scene, input, settings, playheadRef, hold: holding });
  const stored = useMemo(() => (holding ? storedLive(project.share, input) : null), [holding, project.share, input]);
  useEffect(() => {
    if (!holding || !input || stored) return;
    setMessage({ tone: 'bad', text: 'The stored result does not fit the shared clips; solving them again.' });
    setHold(null);
  }, [holding, input, stored, setMessage]);
  const rtLive = rt.scene === scene && rt.input === input && rt.live && rt.live.vertices === input?.vertices ? rt.live : null;
  const live = holding ? stored : rtLive;
  // a finished result that belongs to the document as it is now (what Share may send)
  const finished = holding ? !!stored?.report : !!(rtLive?.report && rt.phase === 'done' && rt.upToDate);

  // what the viewer draws
  // a target's length targets make a new input with the same positions: the figures (and the camera) stay
  const figureInput = useKeyed(input, [scene, input?.frames, input?.vertices]);
  const figures = useMemo(
    () => (scene && figureInput ? viewerFigures(scene, figureInput, figureInput.positions) : []),
    [scene, figureInput],
  );
  const ghost = figures;
  // the live result is filled in place as windows stream in: a new view per controller version
  const livePositions = useMemo(() => (live ? { positions: live.positions, version: rt.version } : null),
    [live, rt.version]);
  const frames = useMemo(() => (livePositions && scene
    ? scene.characters.map((_, c) => jointFrames(input, c, livePositions.positions)) : null),
  [livePositions, scene, input]);
  const track = useMemo(() => (input ? vertexTrack(input, livePositions ? livePositions.positions : input.positions) : null),
    [input, livePositions]);
  const propViews = useMemo(() => (input?.props?.length
    ? solvedPropPoses(input, livePositions ? livePositions.positions : input.positions)
      .map((poses, k) => ({ ...input.props[k].prop, poses })) : []), [input, livePositions]);
  const [layers, setLayers] = useState(NO_LAYERS);
  const scales = useMemo(() => (settings ? { scale: settings.scale, segmentScale: settings.segmentScale } : null), [settings]);
  const tm = useTargetMotions({ targets: tg.targets, key: tg.key, scene, input, live, finished, scales,
    limbIK: layers.limbIK, setMessage });
  const targetView = useTargetView({ targets: tg.targets, scene, figures, motions: tm.motions, layers, colors,
    floorY: input?.floorY ?? 0 });
  useSolveInputProbe(rt.input, rt.scene);
  const [follow, setFollow] = useState(false);
  const [cameraReset, setCameraReset] = useState(0);
  const setLayer = (k) => (v) => setLayers((l) => ({ ...l, [k]: v }));

  const sessionReady = rt.scene === scene && rt.sceneId > 0 && rt.phase !== 'preprocessing' && rt.controller;
  const controller = rt.controller;
  const sessionScene = sessionReady ? rt.sceneId : 0; // a new scene in the same session fetches anew
  const fetchEdges = useMemo(() => {
    if (sessionScene) return (f) => controller.meshEdges(f);
    if (solver.state === 'ready' && input) {
      const ref = vertexTrack(input, input.positions);
      return (f) => solver.client.meshEdges(ref.positionsAt(f));
    }
    return null;
  }, [sessionScene, controller, solver.state, solver.client, input]);
  const mesh = useMeshEdges({ fetchEdges, frame: playback.frame, enabled: layers.mesh });

  const bones = useMemo(() => (input && doc ? input.bones.map((b) => ({
    a: b.a, b: b.b, character: b.character,
    radius: b.radius * (doc.characters[b.character]?.scale ?? 1) * (doc.characters[b.character]?.segmentScale[SEGMENTS[b.segment]] ?? 1),
  })) : []), [input, doc]);
  const bodies = useMemo(() => (input ? input.characters.map((ch, c) => ({
    color: colors[c],
    bones: input.bones.filter((b) => b.character === c),
    feet: ch.feet.flatMap((f) => [f.ankle, f.toe]).filter((v) => v >= 0),
  })) : []), [input, colors]);

  // the last finished run: measures, plants, per-character bone error
  const [result, setResult] = useState(null);
  const [curve, setCurve] = useState(null);
  useEffect(() => { setResult(null); setCurve(null); }, [scene]);
  // a new report (and only that) makes a new result, with the settings' scale it was solved with
  const onReport = useEffectEvent((report) => {
    if (!doc) return;
    setResult({
      report,
      perCharacter: report.metrics?.boneErrorPctPerCharacterPerFrame ?? null,
      iterations: iterationSeries(report),
      scale: settings.scale,
    });
  });
  const report = live?.report;
  useEffect(() => { if (report) onReport(report); }, [report]);
  useEffect(() => {
    if (!result || curve || !sessionReady) return;
    let alive = true;
    controller.keyframeCurve(keyframeCounts(frameCount)).then((c) => { if (alive) setCurve(c); }, () => {});
    return () => { alive = false; };
  }, [result, curve, sessionReady, controller, frameCount]);

  // playback, seeking, keyboard
  const { seek, frame } = playback;
  const userSeek = useCallback((f) => { seek(f); controller?.seek(f); }, [seek, controller]);
  const step = useCallback((d) => userSeek(frameCount ? (frame + d + frameCount) % frameCount : 0), [userSeek, frame, frameCount]);

  // posture edits
  const [selection, setSelection] = useState(null);
  const [selectedEdit, setSelectedEdit] = useState(null);
  useEffect(() => { setSelection(null); setSelectedEdit(null); }, [project.id]);
  const editsRef = useRef([]);
  editsRef.current = doc?.edits ?? [];
  const onSelectJoint = useCallback((sel) => {
    setSelection(sel);
    const e = sel && editsRef.current.find((x) => x.character === sel.character && x.joint === sel.joint && x.frame === playheadRef.current);
    setSelectedEdit(e ? e.id : null);
  }, []);
  useKeyboard({ onToggle: playback.toggle, onStep: step, onSeek: userSeek, onUndo: editor.undo, onRedo: editor.redo,
    onDeselect: () => onSelectJoint(null), frame, frameCount, marks: markFrames(live?.keyframes, doc?.edits) });
  const dispatch = editor.dispatch;
  const onDragJoint = useCallback(({ character, joint, position }) => {
    if (!input) return;
    const vertex = input.vertexInfo.jointToVertex[character][joint];
    const f = playheadRef.current;
    const existing = editsRef.current.find((e) => e.vertex === vertex && e.frame === f);
    if (existing) {
      dispatch({ type: 'updateEdit', id: existing.id, patch: { target: position } });
      setSelectedEdit(existing.id);
    } else {
      const id = Date.now();
      dispatch({ type: 'addEdit', edit: { id, character, joint, vertex, frame: f, target: position, fadeIn: 10, fadeOut: 10 } });
      setSelectedEdit(id);
    }
  }, [input, dispatch]);
  const edits = doc?.edits ?? NO_EDITS;
  useEffect(() => { if (selectedEdit && !edits.some((e) => e.id === selectedEdit)) setSelectedEdit(null); }, [edits, selectedEdit]);
  const selectEdit = useCallback((id) => {
    setSelectedEdit(id);
    const e = editsRef.current.find((x) => x.id === id);
    if (e) setSelection({ character: e.character, joint: e.joint });
  }, []);

  // export and share
  const exp = useExport({ live, scene, input, doc, title: project.title, targets: tg.targets, limbIK: layers.limbIK,
    setMessage });
  const exporting = exp.task;
  const runExport = exp.run;
  const solveUnderway = !finished && !!scene && solver.state !== 'error' && rt.phase !== 'error'
    && (solver.state === 'loading' || rt.phase === 'preprocessing' || rt.phase === 'solving' || (!holding && !rt.upToDate));
  const share = useShare({ project, doc, live, targets: tg.targets, props: pr.props, finished, solveUnderway, rt, setMessage });
  const sharing = share.task;
  const onResolve = () => { if (holding) setHold(null); else rt.resolve(); };

  // progress for anything slower than half a second
  const windows = live?.windows ?? [];
  const solvedWindows = live ? live.windowState.reduce((n, s) => n + (s === 2 ? 1 : 0), 0) : 0;
  let task = exporting ?? sharing ?? busy ?? tg.task ?? tm.task ?? null;
  if (!task && rt.phase === 'preprocessing' && rt.scene === scene) task = { label: 'Preprocessing the scene', fraction: null, since: rt.preprocessStartedAt ?? 0 };
  if (!task && rt.phase === 'solving' && live) {
    task = { label: 'Solving', since: rt.solveStartedAt, fraction: (live.timing.lv0Ms !== null ? 0.15 : 0) + 0.85 * (windows.length ? solvedWindows / windows.length : 0) };
  }

  const stateCode = live?.frameState?.[Math.min(frame, frameCount - 1)];
  const frameState = stateCode === 2 ? 'solved' : stateCode === 1 ? 'preview' : 'original';
  const isolated = typeof window !== 'undefined' && window.crossOriginIsolated === true;
  const edgeCount = mesh.edges ? mesh.edges.length >> 1 : 0;
  let meshHint = null;
  if (layers.mesh) {
    if (solver.state !== 'ready') meshHint = solver.state === 'error' ? 'solver unavailable' : 'waiting for solver…';
    else meshHint = mesh.edges ? `${edgeCount} edges · ${input?.vertices ?? 0} vertices` : 'computing…';
  }
  const sceneState = project.state === 'ready' && scene ? 'ready' : project.state;
  const viewerCharactersForList = figures.map((f, i) => ({ ...f, color: colors[i] }));
  const jointNames = useMemo(() => scene?.characters.map((c) => c.joints.map((j) => j.name)) ?? [], [scene]);

  return (
    <div
      className="app"
      data-scene-state={sceneState}
      data-solve-phase={rt.scene === scene ? rt.phase : 'idle'}
      data-undo={editor.steps}
      data-solves={rt.solves}
      data-result={holding && stored ? 'stored' : live ? (live.report ? 'solved' : 'solving') : 'none'}
      data-target-ik={tm.limbIK ? 'on' : 'off'}
      data-dragging={drop.dragging}
      {...drop.handlers}
    >
      <header className="topbar">
        <h1 className="brand">Duet</h1>
        <Pitch />
        <OpenClips onFiles={openFiles} onDemo={loadDemo} />
        <span className="scene-title">
          {sceneState === 'ready' && project.title}
          {sceneState === 'loading' && (busy?.label ? `${busy.label}…` : 'Loading…')}
        </span>
        {holding && stored && <span className="stored-badge" data-testid="stored-result" title="The shared positions and measures, as stored; nothing has been solved here yet">Shared result, as stored</span>}
        <div className="topbar-actions">
          <button type="button" className="small-button" onClick={editor.undo} disabled={!editor.canUndo} title="Ctrl+Z">Undo</button>
          <button type="button" className="small-button" onClick={editor.redo} disabled={!editor.canRedo} title="Ctrl+Shift+Z">Redo</button>
          <button type="button" className="small-button" onClick={() => runExport('bvh')} disabled={!live || !!exporting}>Export BVH</button>
          <button type="button" className="small-button" onClick={() => runExport('gltf')} disabled={!live || !!exporting}>Export glTF</button>
          <button type="button" className="small-button" onClick={onResolve} disabled={!scene || !rt.controller || (!holding && rt.phase === 'solving')}
            title="Run the solver again with these settings">Re-solve</button>
          <button type="button" className="small-button" onClick={share.onShare} disabled={!scene || !!sharing}>Share</button>
        </div>
        <StatusLine isolated={isolated} solver={solver} sceneError={project.error} meshError={layers.mesh ? mesh.error : null}
          solveError={rt.scene === scene ? rt.error : null} />
      </header>
      <ProgressBar task={task} />
      <MessageBar message={message} onClose={() => setMessage(null)} />
      <ShareLink link={share.link} onClose={share.clearLink} onDelete={share.onDelete} />
      <main className="workspace">
        <aside className="side-panel left">
          {project.takeInfo?.length > 0 && (
            <Panel title="Takes">
              <TakePicker takeInfo={project.takeInfo} onChoose={chooseTake} />
            </Panel>
          )}
          <Panel title="Characters">
            <ScenePanel characters={viewerCharactersForList} doc={doc} dispatch={dispatch} disabled={!scene}
              extra={(i, name) => (
                <TargetPanel name={name} target={tg.targets[i]} sourceJoints={jointNames[i] ?? []} disabled={!scene}
                  onLoad={(f) => tg.load(i, f)} onClear={() => tg.clear(i)} onEdit={(j, s) => tg.edit(i, j, s)}
                  onReset={() => tg.reset(i)} />
              )} />
            <PropsPanel props={pr.props} names={names} disabled={!scene} onAdd={pr.add} onUpdate={pr.update} onRemove={pr.remove} />
          </Panel>
          <Panel title="Solver">
            <SolverPanel settings={doc?.settings} dispatch={dispatch} disabled={!scene} />
          </Panel>
          {scene && (
            <Panel title="Clip">
              <dl className="facts">
                <dt>Frames</dt><dd>{frameCount}</dd>
                <dt>Rate</dt><dd>{Math.round(fps * 100) / 100} fps</dd>
                <dt>Length</dt><dd>{(frameCount / fps).toFixed(2)} s</dd>
                <dt>Source</dt><dd>{scene.frameCount} frames at {Math.round(scene.fps * 100) / 100}/s</dd>
                <dt>Vertices</dt><dd>{input?.vertices}</dd>
              </dl>
            </Panel>
          )}
        </aside>
        <Viewport
          figures={figures}
          frames={frames}
          ghost={ghost}
          frame={playback.frame}
          track={track}
          trackColors={colors}
          floorY={input?.floorY ?? 0}
          meshEdges={mesh.edges}
          layers={layers}
          bones={bones}
          plants={result?.report?.plants}
          bodies={bodies}
          follow={follow}
          selection={selection}
          onSelectJoint={onSelectJoint}
          onDragJoint={onDragJoint}
          cameraResetToken={cameraReset}
          targets={targetView.targets}
          targetMotions={targetView.motions}
          targetGhosts={targetView.ghosts}
          sourceColors={targetView.sourceColors}
          props={propViews}
        >
          <DropHint empty={!scene} dragging={drop.dragging} />
          <span className={`frame-badge ${frameState}`} aria-hidden="true">{frameState === 'preview' ? 'Lv0 preview' : frameState === 'solved' ? 'Solved' : 'Original'}</span>
        </Viewport>
        <aside className="side-panel right">
          <Panel title="View">
            <div className="toggles">
              <Toggle label="Original motion (ghost)" checked={layers.ghost} onChange={setLayer('ghost')} disabled={!scene} />
              <Toggle label="Interaction mesh" checked={layers.mesh} onChange={setLayer('mesh')} disabled={!scene} hint={meshHint} />
              <Toggle label="Planted feet" checked={layers.plants} onChange={setLayer('plants')} disabled={!scene} hint={layers.plants && !result ? 'after the first solve' : null} />
              <Toggle label="Collision capsules" checked={layers.capsules} onChange={setLayer('capsules')} disabled={!scene} />
              <Toggle label="Centre of gravity and support" checked={layers.balance} onChange={setLayer('balance')} disabled={!scene} />
              <Toggle label="Follow the pair" checked={follow} onChange={setFollow} disabled={!scene} />
            </div>
            {tg.targets.some(Boolean) && <TargetToggles layers={layers} setLayer={setLayer} solved={!!finished} />}
            <button type="button" className="small-button" onClick={() => setCameraReset((n) => n + 1)} disabled={!scene}>Reset camera</button>
          </Panel>
          <Panel title="Posture edits">
            <EditsPanel edits={edits} names={names} jointNames={jointNames} selectedId={selectedEdit} onSelect={selectEdit}
              dispatch={dispatch} onGoTo={userSeek} />
          </Panel>
          <Panel title="Measures">
            <MeasuresPanel report={result?.report} stale={rt.phase === 'solving'} perCharacter={result?.perCharacter}
              names={names} colors={colors} curve={curve} iterations={result?.iterations} frame={playback.frame}
              scale={result?.scale} />
          </Panel>
        </aside>
      </main>
      <footer className="transport-bar">
        <Timeline
          frame={playback.frame}
          frameCount={frameCount}
          fps={fps}
          playing={playback.playing}
          onToggle={playback.toggle}
          onSeek={userSeek}
          loop={playback.loop}
          onLoop={playback.setLoop}
          speed={playback.speed}
          onSpeed={playback.setSpeed}
          disabled={!scene}
          windows={windows}
          windowState={live?.windowState}
          solving={rt.phase === 'solving'}
          keyframes={live?.keyframes ?? []}
          edits={edits}
          selectedEdit={selectedEdit}
          frameState={frameState}
        />
      </footer>
    </div>
  );
}

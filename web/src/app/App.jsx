// The editor page: a thin composition of hooks, one concern each, in the order values flow:
// clips (useProject) -> the editor document with undo/redo and a share's hold
// (useProjectDocument) -> edited scene -> solver input (useSceneInput) -> the solve session or
// the stored result (useSolveResult) -> the last finished run (useRunResult) -> viewer
// (useViewerData), timeline, measures, export (useExport), share (useShare). A shared result
// (/s/<id>) shows the stored positions and report as they are until "Re-solve" or a change.
import { useCallback, useMemo, useState } from 'react';
import { useProject } from './useProject.js';
import { useProjectDocument } from './useProjectDocument.js';
import { useSceneInput, SOLVER_FPS } from './useSceneInput.js';
import { usePlayback } from './usePlayback.js';
import { useSolver } from './useSolver.js';
import { useSolveResult } from './useSolveResult.js';
import { useRunResult } from './useRunResult.js';
import { useViewerData } from './useViewerData.js';
import { useViewLayers } from './useViewLayers.js';
import { useNaiveView } from './useNaiveView.js';
import { usePostureEdits } from './usePostureEdits.js';
import { usePins } from './usePins.js';
import { useKeyboard } from './useKeyboard.js';
import { useFileDrop } from './useFileDrop.js';
import { useExport } from './useExport.js';
import { useTargets, useTargetMotions, useTargetView, useSolveInputProbe } from './useTargets.js';
import { useShare } from './useShare.js';
import { useSharedFrame } from './useSharedFrame.js';
import { progressTask, frameStateAt } from './progress-task.js';
import { markFrames } from '../model/timeline-marks.js';
import { solverSettings } from '../../../core/editor/document.js';
import { Viewport } from '../ui/Viewport.jsx';
import { Timeline } from '../ui/Timeline.jsx';
import { ProgressBar } from '../ui/ProgressBar.jsx';
import { MessageBar } from '../ui/MessageBar.jsx';
import { ShareLink } from '../ui/ShareLink.jsx';
import { DropHint } from '../ui/DropHint.jsx';
import { TopBar } from '../ui/TopBar.jsx';
import { CompareSwitch } from '../ui/CompareSwitch.jsx';
import { useProps } from './useProps.js';
import { LeftPanels, RightPanels } from './SidePanels.jsx';
import { useTopBar } from './useTopBar.js';
import { solvedPropPoses } from '../../../core/solver/export-props.js';

const BADGE = { preview: 'Lv0 preview', solved: 'Solved', original: 'Original' };

export default function App() {
  const solver = useSolver();
  // opened files are read in the solver worker (a long take never freezes the page)
  const { project, message, setMessage, busy, loadDemo, openFiles, chooseTake } = useProject({
    readClip: solver.client?.readClip,
  });
  const drop = useFileDrop(openFiles);
  const { editor, doc, holding, release } = useProjectDocument({ project, setMessage });
  const { dispatch } = editor;
  // the performers' own characters (issue #11); their mapping edits are document changes
  const tg = useTargets({ project, setMessage, mappings: doc?.mappings ?? null, dispatch });
  const pr = useProps({ project, setMessage }); // props (issue #18)
  const [hoverJoint, setHoverJoint] = useState(null); // { character, joint }: a mapping row under the pointer
  const { scene, input, names, colors, jointNames, bones, bodies, inputClient } = useSceneInput({
    characters: project.characters,
    doc,
    targets: tg.solver,
    props: pr.props,
  });
  const view = useViewLayers();

  const frameCount = input?.frames ?? 0;
  const fps = input?.fps ?? SOLVER_FPS;
  const playback = usePlayback({ fps, frameCount });
  const playheadRef = playback.frameRef;

  const settings = useMemo(() => (doc ? solverSettings(doc) : null), [doc]);
  const sr = useSolveResult({
    solver,
    scene,
    input,
    settings,
    playheadRef,
    share: project.share,
    holding,
    release,
    setMessage,
  });
  const { rt, live, finished } = sr;
  const sessionReady = !!(rt.scene === scene && rt.sceneId > 0 && rt.phase !== 'preprocessing' && rt.controller);
  const { result, curve } = useRunResult({
    scene,
    input,
    report: live?.report ?? null,
    positions: live?.positions,
    run: holding ? settings : rt.settings,
    controller: rt.controller,
    sessionReady,
  });

  const scales = useMemo(
    () => (settings ? { scale: settings.scale, segmentScale: settings.segmentScale } : null),
    [settings],
  );
  const tm = useTargetMotions({
    targets: tg.targets,
    key: tg.key,
    scene,
    input,
    live,
    finished,
    scales,
    limbIK: view.layers.limbIK,
    setMessage,
  });
  // naive vs solved: the naive retarget instead of the result, or as a ghost over it
  const nv = useNaiveView({
    scene,
    input,
    settings,
    result,
    targetMotions: tm.motions,
    targets: tg.targets,
    inputClient,
    ghostShown: view.compare === 'both',
  });
  const { compare } = view;
  const layers = useMemo(
    () => ({
      ...view.layers,
      ghost: view.layers.ghost || compare === 'both',
      naive: view.layers.naive || compare === 'naive',
    }),
    [view.layers, compare],
  );
  const naiveShown = compare === 'naive' && !!nv.positions;
  const vd = useViewerData({
    scene,
    input,
    positions: naiveShown ? nv.positions : (live?.positions ?? null),
    version: naiveShown ? 0 : rt.version,
    solver,
    frame: playback.frame,
    meshShown: layers.mesh,
    session: { ready: sessionReady, controller: rt.controller, sceneId: rt.sceneId },
  });
  const targetView = useTargetView({
    targets: tg.targets,
    scene,
    figures: vd.figures,
    motions: tm.motions,
    layers,
    colors,
    floorY: input?.floorY ?? 0,
    hover: hoverJoint,
  });
  useSolveInputProbe(rt.input, rt.scene);
  // the live positions fill in place: a new view per version
  const liveView = useMemo(
    () => (live ? { positions: live.positions, version: rt.version } : null),
    [live, rt.version],
  );
  const propViews = useMemo(
    () =>
      input?.props?.length
        ? solvedPropPoses(input, liveView ? liveView.positions : input.positions).map((poses, k) => ({
            ...input.props[k].prop,
            poses,
          }))
        : [],
    [input, liveView],
  );

  // playback, seeking, posture edits, keyboard
  const { seek, frame } = playback;
  const controller = rt.controller;
  const userSeek = useCallback(
    (f) => {
      seek(f);
      controller?.seek(f);
    },
    [seek, controller],
  );
  const step = useCallback(
    (d) => userSeek(frameCount ? (frame + d + frameCount) % frameCount : 0),
    [userSeek, frame, frameCount],
  );
  useSharedFrame({ project, frameCount, seek });
  const edits = useMemo(() => doc?.edits ?? [], [doc]);
  const pe = usePostureEdits({ projectId: project.id, input, edits, dispatch, playheadRef });
  const pins = usePins({
    projectId: project.id,
    input,
    selection: pe.selection,
    dispatch,
    playheadRef,
    fps,
    frameCount,
    onSelectJoint: pe.onSelectJoint,
  });
  const marks = useMemo(() => markFrames(live?.keyframes, edits), [live?.keyframes, edits]);
  useKeyboard({
    onToggle: playback.toggle,
    onStep: step,
    onSeek: userSeek,
    onUndo: editor.undo,
    onRedo: editor.redo,
    onDeselect: pins.picking ? pins.cancel : pe.deselect,
    onFrameSelection: view.frameOnSelection,
    onSetIn: playback.setIn,
    onSetOut: playback.setOut,
    range: playback.range,
    frame,
    frameCount,
    marks,
  });

  // export and share
  const exp = useExport({
    live,
    scene,
    input,
    doc,
    title: project.title,
    targets: tg.targets,
    limbIK: layers.limbIK,
    setMessage,
    retargetBVH: solver.client?.retargetBVH,
  });
  const share = useShare({
    project,
    doc,
    live,
    targets: tg.targets,
    props: pr.props,
    finished,
    solveUnderway: sr.underway,
    rt,
    setMessage,
    playheadRef,
  });

  const task = progressTask({
    others: [exp.task, share.task, busy, tg.task, tm.task],
    phase: sr.phase,
    live,
    solveStartedAt: rt.solveStartedAt,
    preprocessStartedAt: rt.preprocessStartedAt,
  });
  const frameState = frameStateAt(live, frame, frameCount);
  const sceneState = project.state === 'ready' && scene ? 'ready' : project.state;
  const characterList = useMemo(() => vd.figures.map((f, i) => ({ ...f, color: colors[i] })), [vd.figures, colors]);
  const loadingTitle = `${busy?.label ?? 'Loading'}…`;
  const title = sceneState === 'ready' ? project.title : sceneState === 'loading' ? loadingTitle : '';
  const { actions, status } = useTopBar({
    editor,
    exp,
    share,
    sr,
    scene,
    live,
    holding,
    rt,
    solver,
    project,
    layers,
    vd,
  });

  return (
    <div
      className="app"
      data-scene-state={sceneState}
      data-solve-phase={sr.phase}
      data-undo={editor.steps}
      data-solves={rt.solves}
      data-result={holding && sr.stored ? 'stored' : live ? (live.report ? 'solved' : 'solving') : 'none'}
      data-target-ik={tm.limbIK ? 'on' : 'off'}
      data-dragging={drop.dragging}
      data-compare={compare}
      {...drop.handlers}
    >
      <TopBar
        onFiles={openFiles}
        onDemo={loadDemo}
        title={title}
        storedShown={holding && !!sr.stored}
        actions={actions}
        status={status}
      />
      <MessageBar message={message} onClose={() => setMessage(null)} />
      <ShareLink link={share.link} onClose={share.clearLink} onDelete={share.onDelete} />
      <ProgressBar task={task} />
      <main className="workspace">
        <LeftPanels
          project={project}
          chooseTake={chooseTake}
          characterList={characterList}
          doc={doc}
          dispatch={dispatch}
          scene={scene}
          input={input}
          tg={tg}
          pr={pr}
          names={names}
          jointNames={jointNames}
          setHoverJoint={setHoverJoint}
          frameCount={frameCount}
          fps={fps}
        />
        <Viewport
          figures={vd.figures}
          frames={vd.frames}
          ghost={compare === 'both' && nv.figures ? nv.figures : vd.figures}
          frame={playback.frame}
          track={vd.track}
          trackColors={colors}
          floorY={input?.floorY ?? 0}
          meshEdges={vd.mesh.edges}
          layers={layers}
          bones={bones}
          plants={result?.report?.plants}
          bodies={bodies}
          follow={view.follow}
          selection={pe.selection}
          onSelectJoint={pins.onSelectJoint}
          onDragJoint={pe.onDragJoint}
          cameraResetToken={view.cameraReset}
          frameSelectionToken={view.frameSelection}
          targets={targetView.targets}
          targetMotions={targetView.motions}
          targetGhosts={targetView.ghosts}
          sourceColors={targetView.sourceColors}
          props={propViews}
        >
          <DropHint empty={!scene} dragging={drop.dragging} />
          {scene && <CompareSwitch value={compare} onChange={view.setCompare} />}
          <span className={`frame-badge ${naiveShown ? 'naive' : frameState}`} aria-hidden="true">
            {naiveShown ? 'Naive retarget' : BADGE[frameState]}
          </span>
        </Viewport>
        <RightPanels
          view={view}
          vd={vd}
          compare={compare}
          layers={layers}
          scene={scene}
          result={result}
          finished={finished}
          tg={tg}
          edits={edits}
          names={names}
          jointNames={jointNames}
          pe={pe}
          pins={pins}
          pinList={doc?.pins}
          dispatch={dispatch}
          userSeek={userSeek}
          rt={rt}
          colors={colors}
          curve={curve}
          frame={playback.frame}
        />
      </main>
      <footer className="transport-bar">
        <Timeline
          frame={playback.frame}
          frameCount={frameCount}
          fps={fps}
          playing={playback.playing}
          onToggle={playback.toggle}
          onSeek={userSeek}
          onStep={step}
          loop={playback.loop}
          onLoop={playback.setLoop}
          speed={playback.speed}
          onSpeed={playback.setSpeed}
          range={playback.range}
          onSetIn={playback.setIn}
          onSetOut={playback.setOut}
          onClearRange={playback.clearRange}
          disabled={!scene}
          windows={live?.windows ?? []}
          windowState={live?.windowState}
          solving={rt.phase === 'solving'}
          keyframes={live?.keyframes ?? []}
          edits={edits}
          selectedEdit={pe.selectedEdit}
          frameState={frameState}
          breaks={nv.breaks}
        />
      </footer>
    </div>
  );
}

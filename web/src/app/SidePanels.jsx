// The editor's two side panels as App lays them out: characters, props, solver and clip facts on
// the left; view layers, posture edits and measures on the right. Only layout: every value and
// handler comes from App's hooks, and the panels inside are memoised on what they get.
import { useCallback } from 'react';
import { Panel } from '../ui/Panel.jsx';
import { ScenePanel } from '../ui/ScenePanel.jsx';
import { SolverPanel } from '../ui/SolverPanel.jsx';
import { EditsPanel } from '../ui/EditsPanel.jsx';
import { PinsPanel } from '../ui/PinsPanel.jsx';
import { MeasuresPanel } from '../ui/MeasuresPanel.jsx';
import { TakePicker } from '../ui/TakePicker.jsx';
import { TargetPanel } from '../ui/TargetPanel.jsx';
import { ViewPanel } from '../ui/ViewPanel.jsx';
import { ClipFacts } from '../ui/ClipFacts.jsx';
import { PropsPanel } from '../ui/PropsPanel.jsx';

export function LeftPanels({
  project,
  chooseTake,
  characterList,
  doc,
  dispatch,
  scene,
  input,
  tg,
  pr,
  names,
  jointNames,
  setHoverJoint,
  frameCount,
  fps,
}) {
  const targetCard = useCallback(
    (i, name) => (
      <TargetPanel
        name={name}
        target={tg.targets[i]}
        sourceJoints={jointNames[i] ?? []}
        disabled={!scene}
        onLoad={(f) => tg.load(i, f)}
        onClear={() => tg.clear(i)}
        onEdit={(j, src) => tg.edit(i, j, src)}
        onReset={() => tg.reset(i)}
        onHover={(joint) => setHoverJoint(joint ? { character: i, joint } : null)}
      />
    ),
    [tg, jointNames, scene, setHoverJoint],
  );
  return (
    <aside className="side-panel left" aria-label="Characters and solver">
      {project.takeInfo?.length > 0 && (
        <Panel title="Takes">
          <TakePicker takeInfo={project.takeInfo} onChoose={chooseTake} />
        </Panel>
      )}
      <Panel title="Characters">
        <ScenePanel characters={characterList} doc={doc} dispatch={dispatch} disabled={!scene} extra={targetCard} />
        <PropsPanel
          props={pr.props}
          names={names}
          disabled={!scene}
          onAdd={pr.add}
          onUpdate={pr.update}
          onRemove={pr.remove}
        />
      </Panel>
      <Panel title="Solver">
        <SolverPanel settings={doc?.settings} dispatch={dispatch} disabled={!scene} bones={input?.bones} />
      </Panel>
      {scene && (
        <Panel title="Clip">
          <ClipFacts
            frames={frameCount}
            fps={fps}
            sourceFrames={scene.frameCount}
            sourceFps={scene.fps}
            vertices={input?.vertices}
          />
        </Panel>
      )}
    </aside>
  );
}

export function RightPanels({
  view,
  vd,
  compare,
  layers,
  scene,
  result,
  finished,
  tg,
  edits,
  names,
  jointNames,
  pe,
  pins,
  pinList = [],
  dispatch,
  userSeek,
  rt,
  colors,
  curve,
  frame,
}) {
  return (
    <aside className="side-panel right" aria-label="View, edits and measures">
      <Panel title="View">
        <ViewPanel
          layers={view.layers}
          setLayer={view.setLayer}
          follow={view.follow}
          setFollow={view.setFollow}
          disabled={!scene}
          meshHint={vd.meshHint}
          ghostHint={compare === 'both' ? 'showing the naive retarget' : null}
          plantsHint={layers.plants && !result ? 'after the first solve' : null}
          targets={tg.targets.some(Boolean)}
          solved={!!finished}
          onResetCamera={view.resetCamera}
        />
      </Panel>
      <Panel title="Posture edits">
        <EditsPanel
          edits={edits}
          names={names}
          jointNames={jointNames}
          selectedId={pe.selectedEdit}
          onSelect={pe.selectEdit}
          dispatch={dispatch}
          onGoTo={userSeek}
        />
      </Panel>
      <Panel title="Pinned contacts">
        <PinsPanel
          pins={pinList}
          names={names}
          jointNames={jointNames}
          selection={pe.selection}
          picking={pins.picking}
          onStart={pins.start}
          onCancel={pins.cancel}
          dispatch={dispatch}
          errors={result?.pinErrors}
        />
      </Panel>
      <Panel title="Measures">
        <MeasuresPanel
          report={result?.report}
          stale={rt.phase === 'solving'}
          perCharacter={result?.perCharacter}
          names={names}
          colors={colors}
          curve={curve}
          iterations={result?.iterations}
          frame={frame}
          scale={result?.scale}
        />
      </Panel>
    </aside>
  );
}

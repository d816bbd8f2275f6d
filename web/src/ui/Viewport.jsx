// Hosts the three.js viewer in a canvas and pushes props into it (one way: props -> viewer).
// Exposes what it draws as data attributes for tests and tools:
//   data-characters, data-props (props drawn), data-frame, data-mesh-edges (edges drawn now; 0 when hidden),
//   data-ghosts, data-capsules, data-plants, data-balance, data-selection ("c:j" or ""),
//   data-targets (characters drawn as their target character), data-skinned (of those, with a
//   skinned mesh), data-target-ghosts (target rest poses drawn), data-highlight (figures with
//   the mapped chains coloured), data-chain-joints (capture joints coloured).
//   window.duetView.targetBox(c): the screen rectangle of
//   character c's target as drawn now (CSS pixels) or null.
//   data-hover ("c:j" of the joint under the pointer, or ""), whose name shows in the
//   .joint-hover label beside it.
// window.duetView.projectJoint(c, j) gives a joint's position in the canvas (CSS pixels);
// window.duetView.jointPosition(c, j) its world position as drawn ({ shown, motion }: shown is
// the drag's preview while one is up, motion the frames of the result);
// window.duetView.camera() the orbit camera ({ target, position }, world metres; F frames the selection);
// window.duetView.positions(frame) the vertex positions drawn at a solver frame (metres,
// [x, y, z] per vertex, flat), window.duetView.track() all of them ({ frames, vertices, positions }),
// window.duetView.shaders() the shader programs (program-warmup.js info(): held, linked, "id material" per program),
// window.duetView.renders() how many frames the viewer has drawn, window.duetView.props() the props
// drawn now ([{ name, kind, box, matrix }], matrix column-major 4x4, metres).
import { useEffect, useLayoutEffect, useRef, useState } from 'react';
import { createViewer } from '../viewer/viewer.js';
import './viewport-hover.css';

export function Viewport({
  figures,
  frames,
  ghost,
  frame,
  track,
  trackColors,
  floorY,
  meshEdges,
  layers,
  bones,
  plants,
  bodies,
  follow,
  selection,
  onSelectJoint,
  onDragJoint,
  editing = true,
  cameraResetToken = 0,
  frameSelectionToken = 0,
  children,
  targets = null,
  targetMotions = null,
  targetGhosts = null,
  sourceColors = null,
  props = null,
}) {
  const canvasRef = useRef(null);
  const [viewer, setViewer] = useState(null);
  const [info, setInfo] = useState({});
  const [hover, setHover] = useState(null);
  const trackRef = useRef(track); // the track window.duetView reads (tests), without a new viewer per track
  useLayoutEffect(() => {
    trackRef.current = track;
  }, [track]);

  useEffect(() => {
    let renders = 0; // frames the viewer has drawn (bench/playback.mjs counts them)
    const v = createViewer(canvasRef.current, {
      onRender: () => {
        renders += 1;
      },
    });
    setViewer(v);
    window.duetView = {
      renders: () => renders,
      projectJoint: (c, j) => v.projectJoint(c, j),
      jointPosition: (c, j) => v.jointPosition(c, j),
      camera: () => v.cameraState(),
      info: () => v.info(),
      shaders: () => v.shaders(),
      props: () => v.drawnProps(),
      targetBox: (c) => v.targetScreenBox(c),
      positions: (f) => (trackRef.current ? Array.from(trackRef.current.positionsAt(f)) : null),
      track: () => {
        const t = trackRef.current;
        return t ? { frames: t.frames, vertices: t.count, positions: Array.from(t.positions) } : null;
      },
    };
    return () => {
      v.dispose();
      setViewer(null);
      delete window.duetView;
    };
  }, []);

  useEffect(() => {
    viewer?.setCharacters(figures ?? []);
  }, [viewer, figures]);
  useEffect(() => {
    if (frames) viewer?.setCharacterFrames(frames);
  }, [viewer, frames, figures]);
  useEffect(() => {
    viewer?.setGhost(ghost ?? null);
  }, [viewer, ghost]);
  useEffect(() => {
    if (track) viewer?.setTrack(track, trackColors, floorY);
  }, [viewer, track, trackColors, floorY]);
  useEffect(() => {
    viewer?.setMeshEdges(meshEdges ?? null);
  }, [viewer, meshEdges, track]);
  useEffect(() => {
    viewer?.setBones(bones ?? []);
  }, [viewer, bones]);
  useEffect(() => {
    viewer?.setPlants(plants ?? []);
  }, [viewer, plants]);
  useEffect(() => {
    viewer?.setBodies(bodies ?? []);
  }, [viewer, bodies]);
  useEffect(() => {
    viewer?.setTargets(targets ?? []);
  }, [viewer, targets]);
  useEffect(() => {
    viewer?.setTargetMotions(targetMotions ?? []);
  }, [viewer, targets, targetMotions, figures]);
  useEffect(() => {
    viewer?.setTargetGhosts(targetGhosts ?? []);
  }, [viewer, targetGhosts]);
  useEffect(() => {
    viewer?.setSourceColors(sourceColors ?? []);
  }, [viewer, sourceColors, figures]);
  useEffect(() => {
    viewer?.setLayers(layers);
  }, [viewer, layers]);
  useEffect(() => {
    viewer?.setProps(props ?? []);
  }, [viewer, props]);
  useEffect(() => {
    viewer?.setFollow(follow);
  }, [viewer, follow]);
  useEffect(() => {
    viewer?.setFrame(frame);
  }, [viewer, frame]);
  useEffect(() => {
    if (cameraResetToken) viewer?.frameCamera();
  }, [viewer, cameraResetToken]);
  useEffect(() => {
    if (frameSelectionToken) viewer?.frameSelection();
  }, [viewer, frameSelectionToken]);
  useEffect(() => {
    viewer?.setJointEditing({
      enabled: editing,
      selection,
      onSelect: onSelectJoint,
      onDragEnd: onDragJoint,
      onHover: setHover,
    });
  }, [viewer, editing, selection, onSelectJoint, onDragJoint, figures]);
  // what is drawn, for the data attributes
  // a new state only when something drawn changed (not on every frame of playback)
  useEffect(() => {
    if (!viewer) return;
    const next = viewer.info();
    // read back from the viewer (an external system) once the effects above have drawn
    // eslint-disable-next-line react-hooks/set-state-in-effect -- see the line above
    setInfo((old) => (Object.keys(next).every((k) => k === 'frame' || old[k] === next[k]) ? old : next));
  }, [
    viewer,
    frame,
    frames,
    meshEdges,
    layers,
    plants,
    bones,
    bodies,
    ghost,
    selection,
    figures,
    targets,
    targetMotions,
    targetGhosts,
    props,
  ]);

  return (
    <div
      className="viewport"
      data-characters={info.characters ?? 0}
      data-props={info.props ?? 0}
      data-frame={frame}
      data-mesh-edges={info.meshEdges ?? 0}
      data-ghosts={info.ghosts ?? 0}
      data-capsules={info.capsules ?? 0}
      data-plants={info.plants ?? 0}
      data-balance={info.balance ?? 0}
      data-selection={info.selection ? `${info.selection.character}:${info.selection.joint}` : ''}
      data-hover={hover ? `${hover.character}:${hover.joint}` : ''}
      data-targets={info.targets ?? 0}
      data-skinned={info.skinned ?? 0}
      data-target-ghosts={info.targetGhosts ?? 0}
      data-highlight={(sourceColors ?? []).filter(Boolean).length}
      data-chain-joints={(sourceColors ?? []).reduce((n, list) => n + (list ?? []).filter(Boolean).length, 0)}
    >
      <canvas ref={canvasRef} className="viewport-canvas" aria-label="3D view of the characters" />
      {hover && (
        <div className="joint-hover" data-testid="joint-hover" style={{ left: hover.x, top: hover.y }}>
          {hover.name}
        </div>
      )}
      {children}
    </div>
  );
}

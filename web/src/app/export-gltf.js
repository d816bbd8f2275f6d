// The retargeted result -> one glTF (binary .glb) of the whole scene: per character a rig (its
// joints as a skeleton, named as in the input, with the capsules the view draws skinned to it:
// capture-rig.js) and one animation clip with every joint's rotation (the BVH export's fit, for the
// scaled bones) and translation (onto the solver's joints: the solver's bones are within its bone
// error of the scaled lengths, up to ~20 mm at a frame, which a rotation fit alone cannot follow)
// at the export frames, so Blender, Unity and Unreal import each character as an armature that
// sits on the solve (an engine that keeps only rotations gets the BVH export's motion).
// The same rig exporter as a user's target (core/rig/export-rig.js rigScene, rigClip), three's
// GLTFExporter. Props (issue 18) are nodes of their own beside the characters.
import * as THREE from 'three';
import { GLTFExporter } from 'three/examples/jsm/exporters/GLTFExporter.js';
import { rigClip, rigScene } from '../../../core/rig/export-rig.js';
import { captureRig } from './capture-rig.js';
import { characterColor } from './colors.js';
import { download, exportName, sceneStem } from './download.js';
import { addPropNodes } from './export-props-gltf.js';

function characterGroup(ch, solved, index, tracks) {
  const { rig, motion, hips, extraPositions } = captureRig(ch, solved);
  const { scene, bones } = rigScene(rig);
  const fps = 1 / ch.frameTime;
  tracks.push(...rigClip(rig, bones, motion, { fps, hips }).tracks);
  const times = Float32Array.from({ length: motion.frames }, (_, f) => f * ch.frameTime);
  for (const { joint, values } of extraPositions)
    tracks.push(new THREE.VectorKeyframeTrack(`${bones[joint].uuid}.position`, times, values));
  const group = new THREE.Group();
  group.name = ch.name;
  group.add(...scene.children);
  group.traverse((o) => {
    if (!o.isSkinnedMesh) return;
    o.name = `${ch.name}-capsules`;
    o.material.color.set(characterColor(index));
  });
  return group;
}

/**
 * retargeted: { characters, jointTracks?, props?, propFrameTime? } (export-bvh.js retargetedScene) -> ArrayBuffer
 * (.glb). Without jointTracks only the root is translated (the motion of the BVH export).
 */
export async function sceneToGLB(retargeted, name = 'duet') {
  const root = new THREE.Scene();
  root.name = name;
  const tracks = [];
  retargeted.characters.forEach((ch, i) => root.add(characterGroup(ch, retargeted.jointTracks?.[i], i, tracks)));
  addPropNodes(root, retargeted.props, retargeted.propFrameTime, tracks); // issue 18
  const duration = Math.max(...retargeted.characters.map((c) => c.frameCount * c.frameTime));
  const clip = new THREE.AnimationClip('retargeted', duration, tracks);
  return new GLTFExporter().parseAsync(root, { binary: true, animations: [clip], onlyVisible: false });
}

/** Downloads the scene as <scene>_retargeted.glb (named after the scene's title); returns the name. */
export async function exportGLTF(retargeted, sceneTitle = 'duet-scene') {
  const stem = sceneStem(sceneTitle);
  const glb = await sceneToGLB(retargeted, stem);
  const name = exportName(stem, 'glb');
  download(name, glb, 'model/gltf-binary');
  return name;
}

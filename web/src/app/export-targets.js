// Exports of the performers that have a target character, each on its own rig (core/rig
// export-rig.js): a GLB with the rig's mesh, skin and the animation, and a BVH in the rig's
// hierarchy and joint names. The motion is fitted onto the rig from the positions shown now
// (the rig worker), at the capture's frame rate as the plain exports. Performers without a
// target are exported as before (export-bvh.js, export-gltf.js). No React here.
import { rigCharacter, rigGLB } from '../../../core/rig/export-rig.js';
import { scaleRig } from '../../../core/rig/scale-rig.js';
import { writeBVH } from '../../../core/formats/bvh.js';
import { getRigClient } from '../rig/rig-client.js';
import { download, safeName } from './download.js';
import { exportTimes, exportVertexPositions } from '../../../core/solver/export-frames.js';
import { hasOwnProportions } from '../../../core/rig/solve-defaults.js';

/**
 * The motion on target t of character c for a vertex track (solved positions; or, with
 * frameMap, the vertices at those scene frames: exportVertexPositions).
 */
export function fitTarget(
  t,
  c,
  { scene, input, positions, scale = 1, segmentScale = {}, limbIK = false, frameMap = input.frameMap, plants = null },
  opts,
) {
  // the foot lock on a rig of other proportions than the capture's, as the CLI (core/rig/pose.js)
  const own = hasOwnProportions(input.bones.filter((b) => b.character === c));
  return getRigClient().motion(
    t.key,
    {
      character: scene.characters[c],
      targetToSource: t.targetToSource,
      jointToVertex: input.vertexInfo.jointToVertex[c],
      frames: frameMap.length,
      frameMap,
      vertices: input.vertices,
      floorY: input.floorY,
      positions,
      scale,
      segmentScale,
      limbIK,
      ...(own && plants ? { plants, solverFrameMap: input.frameMap } : {}),
    },
    opts,
  );
}

/**
 * exportTargets(kind, { targets, names, scene, input, positions, scales }) -> file names written.
 * kind 'gltf': <name>.glb per target; 'bvh': <name>.bvh per target. Only targets with a usable
 * mapping. scales: { scale, segmentScale } per character (the rig's bones grow with them, as the
 * solver's length targets did; the skin keeps its bind and stretches); limbIK as in the view;
 * plants: the solve's plant phases (the foot lock).
 */
export async function exportTargets(
  kind,
  { targets, names, scene, input, positions, scales, limbIK, plants },
  { onProgress } = {},
) {
  const written = [];
  // nothing to fit: no forward kinematics of every capture frame (seconds on a long take)
  if (!targets.some((t) => t?.targetToSource)) return written;
  // at the capture's frames, as the plain exports (export-bvh.js): the solved change added to the input there
  const frameMap = exportTimes(scene, input),
    fps = scene.fps;
  const exported = exportVertexPositions(input, positions, frameMap);
  for (const [c, t] of targets.entries()) {
    if (!t?.targetToSource) continue;
    const scale = scales.scale[c] ?? 1,
      segmentScale = scales.segmentScale[c] ?? {};
    const motion = await fitTarget(
      t,
      c,
      { scene, input, positions: exported, frameMap, scale, segmentScale, limbIK, plants },
      { onProgress },
    );
    const rig = scaleRig(t.rig, scene.characters[c], t.targetToSource, scale, segmentScale);
    const base = safeName(names[c] ?? t.rig.name);
    if (kind === 'gltf') {
      const glb = await rigGLB(rig, motion, { fps, hips: motion.hips, name: `${base}-retarget` });
      download(`${base}.glb`, glb, 'model/gltf-binary');
      written.push(`${base}.glb`);
    } else {
      const ch = rigCharacter(rig, motion, { fps, name: base, animated: [motion.hips] });
      download(`${base}.bvh`, writeBVH(ch, { includeRestFrame: false }), 'text/plain');
      written.push(`${base}.bvh`);
    }
    await new Promise((r) => setTimeout(r, 150)); // one download at a time
  }
  return written;
}

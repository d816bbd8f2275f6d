// "Export BVH" / "Export glTF": the retargeted characters as files. A performer with a target
// character is exported on its own rig (export-targets.js); the others as before, one BVH
// each (fitted and written in the solver worker when there is one: retargetBVH) or together
// in one .glb (fitted and made in a worker of its own where workers exist: gltf.worker.js).
// Reports through the message bar; returns the progress task.
import { useState } from 'react';
import { retargetedScene, exportBVH, exportBVHInWorker } from './export-bvh.js';
import { exportGLTF } from './export-gltf.js';
import { exportGLTFInWorker } from './gltf-export-client.js';
import { exportTargets } from './export-targets.js';
import { exportedProps, propCharacter } from '../../../core/solver/export-props.js';
import { exportTimes } from '../../../core/solver/export-frames.js';
import { writeBVH } from '../../../core/formats/bvh.js';
import { download, exportName } from './download.js';

export function useExport({ live, scene, input, doc, title, targets, limbIK, setMessage, retargetBVH = null }) {
  const [task, setTask] = useState(null);
  const run = async (kind) => {
    if (!live || !scene) return;
    const since = performance.now();
    const label = kind === 'bvh' ? 'Exporting BVH' : 'Exporting glTF';
    setTask({ label, since });
    await new Promise((r) => setTimeout(r, 30)); // let the progress state paint
    try {
      const names = doc.characters.map((c) => c.name);
      const onRig = targets.map((t) => !!t?.targetToSource);
      const scales = {
        scale: doc.characters.map((c) => c.scale),
        segmentScale: doc.characters.map((c) => c.segmentScale),
      };
      const positions = live.positions;
      const done = await exportTargets(
        kind,
        { targets, names, scene, input, positions, scales, limbIK, plants: live.report?.plants ?? null },
        { onProgress: (fraction) => setTask({ label, since, fraction }) },
      );
      // the props at the characters' export frames (the capture's), as solved (issue 18)
      const props = input.props?.length ? exportedProps(input, positions, exportTimes(scene, input)) : [];
      const onProgress = (fraction) => setTask({ label, since, fraction });
      if (kind === 'bvh' && retargetBVH && onRig.some((x) => !x) && !props.length) {
        const kept = onRig.map((x) => !x);
        done.push(...(await exportBVHInWorker(retargetBVH, { scene, input, positions, doc, kept }, { onProgress })));
      } else if (kind === 'gltf' && typeof Worker !== 'undefined' && (onRig.some((x) => !x) || props.length)) {
        const kept = onRig.map((x) => !x);
        const job = { scene, input, positions, doc, kept, props, title };
        done.push(await exportGLTFInWorker(job, { onProgress }));
      } else if (onRig.some((x) => !x) || props.length) {
        const retargeted = retargetedScene(scene, input, live.positions, doc);
        retargeted.characters = retargeted.characters.filter((_, c) => !onRig[c]);
        retargeted.jointTracks = retargeted.jointTracks.filter((_, c) => !onRig[c]);
        retargeted.props = props;
        retargeted.propFrameTime = scene.characters[0].frameTime;
        if (kind === 'bvh') {
          done.push(...(await exportBVH(retargeted)));
          for (const { prop, poses } of props.filter((p) => p.prop.kind === 'moving')) {
            const name = exportName(prop.name, 'bvh');
            download(
              name,
              writeBVH(propCharacter(prop, poses, retargeted.propFrameTime), { includeRestFrame: false }),
              'text/plain',
            );
            done.push(name);
          }
        } else done.push(await exportGLTF(retargeted, title || 'duet-scene'));
      }
      const unfinished = live.report ? '' : ' (from the unfinished solve)';
      setMessage({ tone: 'ok', text: `Exported ${done.join(', ')}${unfinished}` });
    } catch (e) {
      setMessage({ tone: 'bad', text: `Export failed: ${e?.message ?? e}` });
    } finally {
      setTask(null);
    }
  };
  return { run, task };
}
